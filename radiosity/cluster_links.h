#pragma once
// Links with a cluster at one end or both. A cluster has one radiosity (the
// area average of its patches') and one irradiance (pushed alike to all its
// patches), as in Sillion's (1995) isotropic clusters; the transport of a link
// receiver ← source (irradiance on the receiver per unit source radiosity) is
// estimated over the ends' own surfaces rather than with the isotropic
// projected area A/4 (docs/design-notes.md, "Clustering", gives the measured
// reason):
//     T = A_s · E[cos θ_r⁺ · cos θ_s⁺ / (π d²)] · V,
// the mean over point pairs drawn uniform by area on the two ends' patches;
// V is the share of that transport no primitive blocks.

#include <cstdint>

#include "lcts/visibility/oracle.h"
#include "radiosity/oracle_tally.h"
#include "radiosity/solver.h"

namespace radiosity {

/// Evaluates cluster links of one solution; thread-safe.
class ClusterLinkEvaluator {
  public:
    /// `sol`, `params` and `oracle` must outlive the evaluator; `plane_tol`
    /// (scene units) decides which side of a plane a point lies on.
    ClusterLinkEvaluator(const Solution& sol, const SolverParams& params,
                         const lcts::VisibilityOracle& oracle, double plane_tol);

    /// False when no energy can flow receiver ← source: a planar end (a patch
    /// or a planar cluster) has the other end's box on or behind its plane.
    bool exchanges(NodeId receiver, NodeId source) const;

    /// An upper bound of the transport T·V: min(A_s / (π d²), 1), d the
    /// distance between the ends' boxes (cos θ ≤ 1 at both ends; 1 when the
    /// boxes touch: what a point of the receiver sees of the source is at most
    /// all its hemisphere, a form factor of 1).
    float transport_bound(NodeId receiver, NodeId source) const;

    /// The link receiver ← source (not both patches, not one node twice):
    /// form_factor the unoccluded T, visibility V, form_factor_max
    /// transport_bound; when the sampled T·V exceeds the bound, form_factor is
    /// lowered to bound / V, so that a link's error never exceeds the bound
    /// that kept it. Casts SolverParams::rays segments through the oracle,
    /// each as a one-segment query between the two patches its end points lie
    /// on, so every backend answers it alike. Only segments whose end points
    /// face each other (cos θ > 0 at both ends' patches) are cast and count
    /// towards V; V is 0 when none does.
    Link evaluate(NodeId receiver, NodeId source);

    /// The oracle's work so far, summed over threads (call between parallel
    /// phases).
    lcts::OracleCounters counters() const { return m_tally.counters(); }
    /// Seconds spent in the oracle so far, summed over threads.
    double visibility_seconds() const { return m_tally.seconds(); }

  private:
    // A patch of node `n`, drawn by area from `u` in [0, 1).
    std::uint32_t pick_patch(NodeId n, float u) const;
    // Point pick % kPatchPoints of patch `patch`.
    const lcts::Vec3& patch_point(std::uint32_t patch, std::uint32_t pick) const;

    // The points a cluster link's segments start and end at: stratified
    // points of each patch (polygon_sample_points), made once.
    static constexpr std::size_t kPatchPoints = 16;

    const Solution& m_sol;
    const SolverParams& m_params;
    const lcts::VisibilityOracle& m_oracle;
    double m_plane_tol;
    std::vector<double> m_cumulative_area;  // over sol.cluster_patches, from 0
    std::vector<lcts::Vec3> m_patch_points;  // kPatchPoints per patch
    OracleTally m_tally;
};

}  // namespace radiosity
