#include "radiosity/cluster_links.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "lcts/util/timer.h"
#include "radiosity/clusters.h"
#include "radiosity/elements.h"
#include "radiosity/parallel_each.h"

namespace radiosity {

using lcts::Vec3;
using lcts::Vec3d;

ClusterLinkEvaluator::ClusterLinkEvaluator(const Solution& sol,
                                           const SolverParams& params,
                                           const lcts::VisibilityOracle& oracle,
                                           double plane_tol)
    : m_sol(sol), m_params(params), m_oracle(oracle), m_plane_tol(plane_tol) {
    // kPatchPoints points per patch, shifted by its key.
    m_patch_points.resize(sol.patches.size() * kPatchPoints);
    parallel_each(sol.patches.size(), [&](std::size_t p) {
        std::uint64_t state = sol.elements[p].key;
        const double u = lcts::uniform_float(state), v = lcts::uniform_float(state);
        lcts::polygon_sample_points(
            sol.elements[p].corners(), kPatchPoints, u, v,
            std::span(m_patch_points).subspan(p * kPatchPoints, kPatchPoints));
    });
    m_cumulative_area.reserve(sol.cluster_patches.size() + 1);
    double sum = 0.0;
    m_cumulative_area.push_back(sum);
    for (std::uint32_t p : sol.cluster_patches) {
        sum += sol.patches[p].area;
        m_cumulative_area.push_back(sum);
    }
}

bool ClusterLinkEvaluator::exchanges(NodeId receiver, NodeId source) const {
    // Whether node `a`, when planar, has some corner of `b`'s box in front.
    auto sees = [&](NodeId a, NodeId b) {
        Vec3 normal;
        float offset = 0.0f;
        if (is_cluster(a)) {
            const Cluster& c = m_sol.clusters[node_index(a)];
            if (!c.planar) return true;
            normal = c.normal;
            offset = c.offset;
        } else {
            const InputPatch& p = m_sol.patches[a];
            normal = p.normal;
            offset = p.normal.dot(p.v[0]);
        }
        const lcts::Aabb::Corners corners = node_box(m_sol, b).corners();
        for (const Vec3& corner : corners.view())
            if (normal.dot(corner) - offset > m_plane_tol) return true;
        return false;
    };
    return sees(receiver, source) && sees(source, receiver);
}

float ClusterLinkEvaluator::transport_bound(NodeId receiver, NodeId source) const {
    const lcts::Aabb a = node_box(m_sol, receiver), b = node_box(m_sol, source);
    const Vec3d gap =
        (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(Vec3::Zero()).cast<double>();
    const double d2 = gap.squaredNorm();
    if (!(d2 > 0.0)) return 1.0f;
    return static_cast<float>(
        std::min(1.0, node_area(m_sol, source) / (std::numbers::pi * d2)));
}

const Vec3& ClusterLinkEvaluator::patch_point(std::uint32_t patch,
                                              std::uint32_t pick) const {
    return m_patch_points[patch * kPatchPoints + pick % kPatchPoints];
}

std::uint32_t ClusterLinkEvaluator::pick_patch(NodeId n, float u) const {
    if (!is_cluster(n)) return n;
    const Cluster& c = m_sol.clusters[node_index(n)];
    const double lo = m_cumulative_area[c.first],
                 hi = m_cumulative_area[c.first + c.count];
    const double x = lo + static_cast<double>(u) * (hi - lo);
    const auto begin = m_cumulative_area.begin() + c.first + 1;
    const auto end = m_cumulative_area.begin() + c.first + c.count;
    const auto i = static_cast<std::uint32_t>(std::upper_bound(begin, end, x) - begin);
    return m_sol.cluster_patches[c.first + i];
}

Link ClusterLinkEvaluator::evaluate(NodeId receiver, NodeId source) {
    Link link;
    link.source = source;
    link.form_factor_max = transport_bound(receiver, source);
    const std::uint64_t seed =
        mix_keys(node_key(m_sol, receiver), node_key(m_sol, source)) ^
        0x7c3a1f5e9d2b4c61ull;
    const int n = std::max(1, m_params.rays);
    // The segments whose end points face each other, with their kernels.
    thread_local std::vector<lcts::Ray> segments;
    thread_local std::vector<lcts::IgnorePrims> ignore;
    thread_local std::vector<double> kernel;
    thread_local std::vector<std::uint8_t> blocked;
    segments.clear();
    ignore.clear();
    kernel.clear();
    double kernel_sum = 0.0;
    for (int k = 0; k < n; ++k) {
        std::uint64_t state = mix_keys(seed, static_cast<std::uint64_t>(k));
        const std::uint32_t pr = pick_patch(receiver, lcts::uniform_float(state));
        const std::uint32_t ps = pick_patch(source, lcts::uniform_float(state));
        const InputPatch& r = m_sol.patches[pr];
        const InputPatch& s = m_sol.patches[ps];
        // One of each patch's points
        const std::uint64_t pick = lcts::splitmix64(state);
        const Vec3& a = patch_point(pr, static_cast<std::uint32_t>(pick));
        const Vec3& b = patch_point(ps, static_cast<std::uint32_t>(pick >> 32));
        const lcts::Ray segment{a, b - a, 0.0f, 1.0f};
        const Vec3d d = segment.dir.cast<double>();  // receiver → source
        const double d2 = d.squaredNorm();
        if (!(d2 > 0.0)) continue;
        const double len = std::sqrt(d2);
        const double cos_r = r.normal.cast<double>().dot(d) / len;
        const double cos_s = -s.normal.cast<double>().dot(d) / len;
        if (!(cos_r > 0.0 && cos_s > 0.0)) continue;
        segments.push_back(segment);
        ignore.emplace_back(r.prim, r.twin, s.prim, s.twin);
        kernel.push_back(cos_r * cos_s / (std::numbers::pi * d2));
        kernel_sum += kernel.back();
    }
    double open = 0.0;  // Σ kernel · unblocked
    if (!segments.empty()) {
        blocked.resize(segments.size());
        lcts::VolumeQuery q;
        q.receiver_box = node_box(m_sol, receiver);
        q.source_box = node_box(m_sol, source);
        q.segments = segments;
        q.ignore = ignore;
        const lcts::Stopwatch clock;
        m_oracle.query_volumes(q, blocked, m_tally.counters_here());
        m_tally.add_seconds(clock.seconds());
        for (std::size_t i = 0; i < segments.size(); ++i)
            if (blocked[i] == 0) open += kernel[i];
    }
    const double area = node_area(m_sol, source);
    link.form_factor = static_cast<float>(area * kernel_sum / n);
    link.visibility = kernel_sum > 0.0 ? static_cast<float>(open / kernel_sum) : 0.0f;
    if (link.form_factor * link.visibility > link.form_factor_max)
        link.form_factor = link.form_factor_max / link.visibility;
    return link;
}

}  // namespace radiosity
