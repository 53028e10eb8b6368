#pragma once
// Refinement of the cluster links (Smits, Arvo & Greenberg 1994; Sillion
// 1995): one root–root self link, split recursively while the power a link
// may carry exceeds eps times the emitted power. A self link becomes the links
// between its cluster's children and their own self links; any other link is
// split at its cluster end (at the larger one when both are clusters) until
// both ends are patches, whose link then joins the element links of
// Refinement.

#include <cstdint>
#include <utility>
#include <vector>

#include "radiosity/cluster_links.h"
#include "radiosity/link_evaluation.h"
#include "radiosity/refinement.h"
#include "radiosity/solver.h"

namespace radiosity {

/// Refines the cluster links of one solution (sol.links_to_clusters and
/// sol.links_from_clusters); patch–patch links it makes go to `elements`.
class ClusterRefinement {
  public:
    /// `power` is the total emitted power (Σ max_rgb(E)·A); sol.total_area
    /// must be set. All references must outlive the refinement.
    ClusterRefinement(Solution& sol, const SolverParams& params,
                      ClusterLinkEvaluator& clusters, LinkEvaluator& evaluator,
                      Refinement& elements, double power);

    /// Refines the root self link with the current radiosity (in parallel
    /// over the root's descendants' sibling pairs).
    void link_root();
    /// Decides every cluster link again with the current radiosity and refines
    /// those above the bound; true when any link was refined.
    bool round();
    /// Drops the cluster links that carry nothing.
    void finish();

  private:
    struct Output {
        std::vector<std::pair<NodeId, Link>> kept;  // receiver, link
        std::vector<std::pair<std::uint32_t, EvaluatedLink>> patch_links;
        bool refined = false;
    };

    // Decides link receiver ← source (`link`: its evaluation, moved from when
    // kept, or null for a new one) and refines it recursively into `out`.
    void refine(NodeId receiver, NodeId source, Link* link, Output& out);
    // Runs refine on each (receiver, source) pair with links[i] (null or a
    // link) and stores the results in task order; true when any was refined.
    bool run(const std::vector<std::pair<NodeId, NodeId>>& pairs,
             std::vector<Link>* links);

    Solution& m_sol;
    ClusterLinkEvaluator& m_clusters;
    LinkEvaluator& m_evaluator;
    Refinement& m_elements;
    double m_threshold, m_least_radiosity;
};

}  // namespace radiosity
