#include "radiosity/solver.h"

#include <algorithm>
#include <optional>

#include "lcts/scene/error.h"
#include "lcts/util/memory.h"
#include "lcts/util/progress.h"
#include "lcts/util/threads.h"
#include "lcts/util/timer.h"
#include "radiosity/cluster_links.h"
#include "radiosity/cluster_refinement.h"
#include "radiosity/clusters.h"
#include "radiosity/elements.h"
#include "radiosity/gathering.h"
#include "radiosity/link_evaluation.h"
#include "radiosity/refinement.h"

namespace radiosity {
namespace {

// Refinement interleaved with iterations (BF refinement, HSA 1991 §5), then
// iterations to the tolerance; fills sol.stats.
void run(const lcts::Scene& scene, const SolverParams& params, const lcts::KdTree* tree,
         Solution& sol) {
    SolveStats& st = sol.stats;
    double power = 0.0, floor = 0.0;
    lcts::Aabb box;
    for (const InputPatch& p : sol.patches) {
        sol.total_area += p.area;
        power += p.area * p.emission.maxCoeff();
        floor = std::max<double>(floor, p.emission.maxCoeff());
        for (int i = 0; i < p.count; ++i) box.extend(p.v[i]);
    }
    floor = std::max(1e-30, 1e-6 * floor);
    const double min_area = params.min_area * sol.total_area;
    const double plane_tol = 1e-6 * static_cast<double>(box.extent().maxCoeff());
    st.threads = lcts::current_threads();

    lcts::Stopwatch clock;
    const std::unique_ptr<lcts::VisibilityOracle> oracle =
        lcts::make_visibility_oracle(params.visibility, scene.geometry, tree);
    st.seconds_setup = clock.seconds();

    make_root_elements(sol);
    LinkEvaluator evaluator(sol, params, *oracle, min_area, plane_tol);
    Refinement refinement(sol, params, evaluator, power, min_area, floor);
    std::optional<ClusterLinkEvaluator> cluster_evaluator;
    std::optional<ClusterRefinement> clustering;
    st.clustered = params.clustering == Clustering::On ||
                   (params.clustering == Clustering::Auto &&
                    sol.patches.size() >= kClusteringFromPatches);
    if (st.clustered) {
        clock.restart();
        build_clusters(sol, plane_tol);
        cluster_evaluator.emplace(sol, params, *oracle, plane_tol);
        clustering.emplace(sol, params, *cluster_evaluator, evaluator, refinement, power);
        st.seconds_setup += clock.seconds();
    }
    if (params.max_memory > 0 && !clustering) {
        const double need = refinement.estimate_patch_links_bytes();
        if (need > static_cast<double>(params.max_memory))
            throw lcts::InputError(
                scene.source, 0,
                std::to_string(sol.patches.size()) + " patches make about " +
                    lcts::readable_bytes(static_cast<std::uint64_t>(need)) +
                    " of top-level links, more than the memory budget of " +
                    lcts::readable_bytes(params.max_memory) +
                    " (--max-memory): linking every pair of patches grows as the "
                    "square of their number; use --clustering on or a coarser scene");
    }
    clock.restart();
    if (clustering)
        clustering->link_root();
    else
        refinement.link_patches();
    st.seconds_refine += clock.seconds();
    double change = 1.0;
    {
        lcts::Progress bar("refine", static_cast<std::uint64_t>(params.max_rounds),
                           params.progress);
        for (int round = 0; round < params.max_rounds; ++round) {
            clock.restart();
            for (int it = 0; it < 50 && st.iterations < params.max_iterations; ++it) {
                change = gather_and_push_pull(sol, floor);
                ++st.iterations;
                if (change < 10.0 * params.tolerance) break;
            }
            st.seconds_solve += clock.seconds();
            clock.restart();
            bool refined = refinement.round();
            if (clustering) refined = clustering->round() || refined;
            st.seconds_refine += clock.seconds();
            bar.advance();
            if (!refined) break;
            ++st.refinement_rounds;
        }
        bar.done();
    }
    st.budget_reached = refinement.budget_reached();
    st.estimated_bytes = refinement.estimated_bytes();
    refinement.finish();
    if (clustering) clustering->finish();

    clock.restart();
    {
        lcts::Progress bar("solve",
                           static_cast<std::uint64_t>(
                               std::max(1, params.max_iterations - st.iterations)),
                           params.progress);
        change = 1.0;
        while (st.iterations < params.max_iterations) {
            change = gather_and_push_pull(sol, floor);
            ++st.iterations;
            bar.advance();
            if (change < params.tolerance) break;
        }
        bar.done();
    }
    st.final_change = change;
    compute_energy(sol, floor);
    st.seconds_solve += clock.seconds();

    st.visibility = evaluator.counters();
    double visibility_seconds = evaluator.visibility_seconds();
    if (cluster_evaluator) {
        st.visibility += cluster_evaluator->counters();
        visibility_seconds += cluster_evaluator->visibility_seconds();
    }
    st.seconds_visibility = visibility_seconds / std::max(1, st.threads);
}

}  // namespace

Solution solve(const lcts::Scene& scene, const SolverParams& params,
               const lcts::KdTree* tree) {
    Solution sol;
    sol.visibility = params.visibility;
    const lcts::Stopwatch clock;
    sol.patches = make_patches(scene);
    sol.stats.seconds_patches = clock.seconds();
    if (sol.patches.empty())
        throw lcts::InputError(scene.source, 0,
                               "the scene has no triangles or polygons to solve");
    lcts::with_threads(params.threads, [&] { run(scene, params, tree, sol); });
    SolveStats& st = sol.stats;
    st.elements = sol.elements.size();
    st.leaves = sol.leaves().size();
    for (const auto& l : sol.links) st.links += l.size();
    st.clusters = sol.clusters.size();
    for (const auto& l : sol.links_to_clusters) st.cluster_links += l.size();
    for (const auto& l : sol.links_from_clusters) st.cluster_links += l.size();
    st.links += st.cluster_links;
    return sol;
}

}  // namespace radiosity
