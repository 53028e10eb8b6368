#include "radiosity/cluster_refinement.h"

#include <algorithm>

#include "radiosity/clusters.h"
#include "radiosity/parallel_each.h"

namespace radiosity {

ClusterRefinement::ClusterRefinement(Solution& sol, const SolverParams& params,
                                     ClusterLinkEvaluator& clusters,
                                     LinkEvaluator& evaluator, Refinement& elements,
                                     double power)
    : m_sol(sol),
      m_clusters(clusters),
      m_evaluator(evaluator),
      m_elements(elements),
      m_threshold(params.eps * power),
      m_least_radiosity(sol.total_area > 0.0 ? power / sol.total_area : 0.0) {}

void ClusterRefinement::refine(NodeId receiver, NodeId source, Link* link, Output& out) {
    // A self link: the pairs of children, each way, and their own self links.
    // A patch (planar, convex) and a planar cluster exchange nothing with
    // themselves.
    if (receiver == source) {
        if (!is_cluster(receiver)) return;
        const Cluster& c = m_sol.clusters[node_index(receiver)];
        if (c.planar) return;
        out.refined = true;
        for (NodeId a : c.children)
            for (NodeId b : c.children) refine(a, b, nullptr, out);
        return;
    }
    // Both ends patches: an element link.
    if (!is_cluster(receiver) && !is_cluster(source)) {
        if (!m_evaluator.faces(m_sol.patches[receiver], m_sol.patches[source])) return;
        EvaluatedLink l = m_evaluator.evaluate(receiver, source, nullptr);
        if (l.link.form_factor > 0.0f)
            out.patch_links.emplace_back(receiver, std::move(l));
        return;
    }
    if (link == nullptr && !m_clusters.exchanges(receiver, source)) return;

    // Power bound: max_rgb(B_s) · T_bound · A_r, B_s at least the scene's
    // mean emitted exitance: a link from a source still dark is kept only
    // where its transport could not carry much once light arrives (its
    // estimate is unbounded where the ends nearly touch). Visibility does
    // not lower the bound: a cluster link's few segments say little of a
    // large cluster's shadows (docs/design-notes.md, "Clustering").
    const double b_s =
        std::max<double>(node_radiosity(m_sol, source).maxCoeff(), m_least_radiosity);
    const double bound = link != nullptr ? link->form_factor_max
                                         : m_clusters.transport_bound(receiver, source);
    if (b_s * bound * node_area(m_sol, receiver) <= m_threshold) {
        out.kept.emplace_back(receiver, link != nullptr
                                            ? std::move(*link)
                                            : m_clusters.evaluate(receiver, source));
        return;
    }

    // Split the cluster end, the larger one when both are clusters.
    out.refined = true;
    const bool split_receiver =
        is_cluster(receiver) &&
        (!is_cluster(source) || node_area(m_sol, receiver) >= node_area(m_sol, source));
    if (split_receiver) {
        for (NodeId c : m_sol.clusters[node_index(receiver)].children)
            refine(c, source, nullptr, out);
    } else {
        for (NodeId c : m_sol.clusters[node_index(source)].children)
            refine(receiver, c, nullptr, out);
    }
}

bool ClusterRefinement::run(const std::vector<std::pair<NodeId, NodeId>>& pairs,
                            std::vector<Link>* links) {
    std::vector<Output> out(pairs.size());
    parallel_each(pairs.size(), [&](std::size_t i) {
        refine(pairs[i].first, pairs[i].second, links ? &(*links)[i] : nullptr, out[i]);
    });
    // Store in task order: link lists do not depend on scheduling.
    for (auto& l : m_sol.links_to_clusters) l.clear();
    for (auto& l : m_sol.links_from_clusters) l.clear();
    bool refined = false;
    for (Output& o : out) {
        refined = refined || o.refined;
        for (auto& [r, l] : o.kept) {
            auto& list = is_cluster(r) ? m_sol.links_to_clusters[node_index(r)]
                                       : m_sol.links_from_clusters[r];
            list.push_back(std::move(l));
        }
        for (auto& [r, l] : o.patch_links) m_elements.add_link(r, std::move(l));
    }
    return refined;
}

void ClusterRefinement::link_root() {
    m_sol.links_to_clusters.resize(m_sol.clusters.size());
    m_sol.links_from_clusters.resize(m_sol.patches.size());
    m_elements.add_link_lists();
    if (m_sol.clusters.empty()) return;
    // The root self link, opened one level per cluster here so that the
    // sibling pairs refine in parallel: every non-planar cluster's self link
    // becomes its children's pairs.
    std::vector<std::pair<NodeId, NodeId>> pairs;
    for (const Cluster& c : m_sol.clusters) {
        if (c.planar) continue;
        const auto [a, b] = c.children;
        pairs.emplace_back(a, b);
        pairs.emplace_back(b, a);
    }
    run(pairs, nullptr);
}

bool ClusterRefinement::round() {
    // Every cluster link, receivers in order, taken out of its list.
    std::vector<std::pair<NodeId, NodeId>> pairs;
    std::vector<Link> links;
    auto take = [&](std::vector<Link>& list, NodeId receiver) {
        for (Link& l : list) {
            pairs.emplace_back(receiver, l.source);
            links.push_back(std::move(l));
        }
    };
    for (std::size_t c = 0; c < m_sol.links_to_clusters.size(); ++c)
        take(m_sol.links_to_clusters[c], static_cast<NodeId>(c) | kClusterNode);
    for (std::size_t p = 0; p < m_sol.links_from_clusters.size(); ++p)
        take(m_sol.links_from_clusters[p], static_cast<NodeId>(p));
    return run(pairs, &links);
}

void ClusterRefinement::finish() {
    auto empty = [](const Link& l) { return !(l.transport() > 0.0f); };
    for (auto& l : m_sol.links_to_clusters) std::erase_if(l, empty);
    for (auto& l : m_sol.links_from_clusters) std::erase_if(l, empty);
}

}  // namespace radiosity
