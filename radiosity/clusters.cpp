#include "radiosity/clusters.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "radiosity/elements.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using lcts::Vec3d;

lcts::Aabb patch_box(const InputPatch& p) {
    lcts::Aabb b;
    for (int i = 0; i < p.count; ++i) b.extend(p.v[i]);
    return b;
}

// Whether every patch of sol.cluster_patches[first, first + count) faces
// `normal` and lies within `tol` of the plane normal · x = offset.
bool in_plane(const Solution& sol, std::uint32_t first, std::uint32_t count,
              const Vec3& normal, float offset, double tol) {
    for (std::uint32_t i = first; i < first + count; ++i) {
        const InputPatch& p = sol.patches[sol.cluster_patches[i]];
        if (!(p.normal.dot(normal) >= 1.0f - 1e-6f)) return false;
        for (int k = 0; k < p.count; ++k)
            if (!(std::abs(normal.dot(p.v[k]) - offset) <= tol)) return false;
    }
    return true;
}

struct Builder {
    Solution& sol;
    double plane_tol;
    std::vector<Vec3> centre;  // per patch

    // The node over cluster_patches[first, first + count): the patch itself
    // when count is 1, else a new cluster (preorder: parents first).
    NodeId build(std::uint32_t first, std::uint32_t count, std::int32_t parent) {
        if (count == 1) {
            const std::uint32_t p = sol.cluster_patches[first];
            sol.patch_cluster[p] = parent;
            return p;
        }
        const auto id = static_cast<std::uint32_t>(sol.clusters.size());
        sol.clusters.emplace_back();
        auto begin = sol.cluster_patches.begin() + first;
        auto end = begin + count;
        // Split at the median centre along the widest axis of the centres.
        lcts::Aabb centres;
        for (auto it = begin; it != end; ++it) centres.extend(centre[*it]);
        int axis = 0;
        centres.extent().maxCoeff(&axis);
        const std::uint32_t half = count / 2;
        std::nth_element(begin, begin + half, end, [&](std::uint32_t a, std::uint32_t b) {
            const float ca = centre[a][axis], cb = centre[b][axis];
            return ca < cb || (ca == cb && a < b);
        });
        const NodeId left = build(first, half, static_cast<std::int32_t>(id));
        const NodeId right =
            build(first + half, count - half, static_cast<std::int32_t>(id));
        Cluster& c = sol.clusters[id];
        c.children = {left, right};
        c.parent = parent;
        c.first = first;
        c.count = count;
        c.key = mix_keys(0x13198a2e03707344ull, id);
        Vec3d emitted = Vec3d::Zero();
        for (auto it = begin; it != end; ++it) {
            const InputPatch& p = sol.patches[*it];
            c.box.extend(patch_box(p));
            c.area += p.area;
            emitted += p.area * p.emission.cast<double>();
        }
        c.radiosity = (emitted / c.area).cast<float>();
        const InputPatch& p0 = sol.patches[*begin];
        c.normal = p0.normal;
        c.offset = p0.normal.dot(p0.v[0]);
        c.planar = in_plane(sol, first, count, c.normal, c.offset, plane_tol);
        return id | kClusterNode;
    }
};

}  // namespace

void build_clusters(Solution& sol, double plane_tol) {
    const auto n = static_cast<std::uint32_t>(sol.patches.size());
    sol.clusters.clear();
    sol.cluster_patches.resize(n);
    std::iota(sol.cluster_patches.begin(), sol.cluster_patches.end(), 0u);
    sol.patch_cluster.assign(n, -1);
    if (n < 2) return;
    Builder b{sol, plane_tol, {}};
    b.centre.reserve(n);
    for (const InputPatch& p : sol.patches) b.centre.push_back(patch_box(p).center());
    sol.clusters.reserve(n - 1);
    b.build(0, n, -1);
}

double node_area(const Solution& sol, NodeId n) {
    return is_cluster(n) ? sol.clusters[node_index(n)].area : sol.patches[n].area;
}

lcts::Aabb node_box(const Solution& sol, NodeId n) {
    return is_cluster(n) ? sol.clusters[node_index(n)].box : patch_box(sol.patches[n]);
}

const Vec3& node_radiosity(const Solution& sol, NodeId n) {
    return is_cluster(n) ? sol.clusters[node_index(n)].radiosity
                         : sol.elements[n].radiosity;
}

std::uint64_t node_key(const Solution& sol, NodeId n) {
    return is_cluster(n) ? sol.clusters[node_index(n)].key : sol.elements[n].key;
}

void pull_cluster_radiosity(Solution& sol) {
    for (std::size_t i = sol.clusters.size(); i-- > 0;) {
        Cluster& c = sol.clusters[i];
        Vec3d sum = Vec3d::Zero();
        for (NodeId k : c.children)
            sum += node_area(sol, k) * node_radiosity(sol, k).cast<double>();
        c.radiosity = (sum / c.area).cast<float>();
    }
}

}  // namespace radiosity
