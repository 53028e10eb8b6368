#include "radiosity/leaf_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace radiosity {
namespace {

using lcts::Vec3;
using lcts::Vec3d;

constexpr std::uint32_t kOne = 1u << Element::kParamBits;

std::uint64_t param_key(std::uint32_t u, std::uint32_t v) {
    return (static_cast<std::uint64_t>(u) << 32) | v;
}

// The sides of its patch's border that corner parameters (u, v) lie on, one
// bit per side: v = 0, u = 1, v = 1, u = 0 for a quad; v = 0, u + v = 1,
// u = 0 for a triangle. An edge whose two ends share a bit lies on the border.
unsigned border_sides(std::uint32_t u, std::uint32_t v, int count) {
    if (count == 3)
        return (v == 0 ? 1u : 0u) | (u + v == kOne ? 2u : 0u) | (u == 0 ? 4u : 0u);
    return (v == 0 ? 1u : 0u) | (u == kOne ? 2u : 0u) | (v == kOne ? 4u : 0u) |
           (u == 0 ? 8u : 0u);
}

// Two patches of one surface: same material, normals within the angle.
bool same_surface(const InputPatch& a, const InputPatch& b) {
    static const double cos_max = std::cos(kSurfaceAngleDegrees * M_PI / 180.0);
    return a.material == b.material && a.normal.dot(b.normal) >= cos_max;
}

// A T-vertex: point q takes (1 − t)·value[a] + t·value[b], from an edge of
// the given length.
struct Constraint {
    std::uint32_t q, a, b;
    float t;
    double length;
};

struct DisjointSets {
    std::vector<std::uint32_t> parent;
    explicit DisjointSets(std::size_t n) : parent(n) {
        std::iota(parent.begin(), parent.end(), 0u);
    }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    // The smaller root stays, so the result does not depend on visiting order.
    void unite(std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

// Points in a uniform grid of cubes of edge `cell`.
class PointGrid {
  public:
    explicit PointGrid(double cell) : m_cell(cell) {}
    void insert(const Vec3& p, std::uint32_t id) { m_cells[key(p)].push_back(id); }
    /// Calls f(id) for every point in the 27 cubes around p's (each point at
    /// most once per call when the cube edge exceeds the search distance).
    template <class F>
    void near(const Vec3& p, F&& f) const {
        const auto c = coords(p);
        for (long long dx = -1; dx <= 1; ++dx)
            for (long long dy = -1; dy <= 1; ++dy)
                for (long long dz = -1; dz <= 1; ++dz) {
                    const auto it = m_cells.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
                    if (it == m_cells.end()) continue;
                    for (std::uint32_t id : it->second) f(id);
                }
    }

  private:
    std::array<long long, 3> coords(const Vec3& p) const {
        return {static_cast<long long>(std::floor(p.x() / m_cell)),
                static_cast<long long>(std::floor(p.y() / m_cell)),
                static_cast<long long>(std::floor(p.z() / m_cell))};
    }
    static std::uint64_t pack(long long x, long long y, long long z) {
        const auto u = [](long long a) {
            return static_cast<std::uint64_t>(a) & 0x1fffffu;
        };
        return (u(x) << 42) | (u(y) << 21) | u(z);
    }
    std::uint64_t key(const Vec3& p) const {
        const auto c = coords(p);
        return pack(c[0], c[1], c[2]);
    }

    double m_cell;
    std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> m_cells;
};

// Within one patch: every point at a dyadic fraction t of the edge a–b
// (parameters ua..vb) is a T-vertex of that edge.
void patch_t_vertices(std::uint32_t ua, std::uint32_t va, std::uint32_t ub,
                      std::uint32_t vb, float ta, float tb,
                      const std::unordered_map<std::uint64_t, std::uint32_t>& index,
                      std::uint32_t ia, std::uint32_t ib, double length,
                      std::vector<Constraint>& out) {
    if (((ua + ub) & 1u) != 0 || ((va + vb) & 1u) != 0) return;
    const std::uint32_t um = (ua + ub) / 2, vm = (va + vb) / 2;
    const auto it = index.find(param_key(um, vm));
    if (it == index.end()) return;
    const float tm = 0.5f * (ta + tb);
    out.push_back({it->second, ia, ib, tm, length});
    patch_t_vertices(ua, va, um, vm, ta, tm, index, ia, ib, length, out);
    patch_t_vertices(um, vm, ub, vb, tm, tb, index, ia, ib, length, out);
}

}  // namespace

LeafMesh build_leaf_mesh(const Solution& sol) {
    LeafMesh m;
    m.leaves = sol.leaves();
    m.cell_of_element.assign(sol.elements.size(), -1);
    m.cells.resize(m.leaves.size());

    // Corner points per patch, keyed by their exact patch parameters
    std::vector<Vec3> pos;
    std::vector<Vec3d> acc;
    std::vector<double> weight;
    std::vector<std::uint32_t> patch_of;
    std::vector<bool> on_border;
    std::vector<Constraint> constraints;
    std::size_t begin = 0;
    while (begin < m.leaves.size()) {
        // leaves() lists the leaves patch by patch
        const std::uint32_t patch = sol.elements[m.leaves[begin]].patch;
        std::size_t end = begin;
        while (end < m.leaves.size() && sol.elements[m.leaves[end]].patch == patch) ++end;
        std::unordered_map<std::uint64_t, std::uint32_t> index;
        for (std::size_t c = begin; c < end; ++c) {
            const std::uint32_t id = m.leaves[c];
            const Element& e = sol.elements[id];
            m.cell_of_element[id] = static_cast<std::int32_t>(c);
            for (int k = 0; k < e.count; ++k) {
                const auto [it, fresh] = index.try_emplace(
                    param_key(e.pu[k], e.pv[k]), static_cast<std::uint32_t>(pos.size()));
                if (fresh) {
                    pos.push_back(e.v[k]);
                    acc.emplace_back(Vec3d::Zero());
                    weight.push_back(0.0);
                    patch_of.push_back(patch);
                    on_border.push_back(
                        border_sides(e.pu[k], e.pv[k], sol.patches[patch].count) != 0);
                }
                m.cells[c][k] = it->second;
                acc[it->second] += e.area * e.radiosity.cast<double>();
                weight[it->second] += e.area;
            }
        }
        for (std::size_t c = begin; c < end; ++c) {
            const Element& e = sol.elements[m.leaves[c]];
            for (int k = 0; k < e.count; ++k) {
                const int k1 = (k + 1) % e.count;
                patch_t_vertices(e.pu[k], e.pv[k], e.pu[k1], e.pv[k1], 0.0f, 1.0f, index,
                                 m.cells[c][k], m.cells[c][k1], (e.v[k1] - e.v[k]).norm(),
                                 constraints);
            }
        }
        begin = end;
    }

    // One point per border position of a surface: border corners of patches
    // of one surface that coincide are merged
    lcts::Aabb box;
    for (const InputPatch& p : sol.patches)
        for (int k = 0; k < p.count; ++k) box.extend(p.v[k]);
    const double tol =
        kPointTolerance * std::max(static_cast<double>(box.extent().norm()), 1e-30);
    DisjointSets sets(pos.size());
    {
        PointGrid grid(4.0 * tol);
        for (std::uint32_t i = 0; i < pos.size(); ++i) {
            if (!on_border[i]) continue;
            grid.near(pos[i], [&](std::uint32_t j) {
                if (patch_of[j] != patch_of[i] && (pos[i] - pos[j]).norm() <= tol &&
                    same_surface(sol.patches[patch_of[i]], sol.patches[patch_of[j]]))
                    sets.unite(i, j);
            });
            grid.insert(pos[i], i);
        }
    }
    std::vector<std::uint32_t> final_id(pos.size());
    std::vector<Vec3d> sum;
    std::vector<double> sum_weight;
    std::vector<std::uint32_t> point_patch;  // one patch of each point's surface
    std::vector<bool> point_on_border;
    for (std::uint32_t i = 0; i < pos.size(); ++i) {
        const std::uint32_t root = sets.find(i);
        if (root == i) {
            final_id[i] = static_cast<std::uint32_t>(m.points.size());
            m.points.push_back(pos[i]);
            sum.emplace_back(Vec3d::Zero());
            sum_weight.push_back(0.0);
            point_patch.push_back(patch_of[i]);
            point_on_border.push_back(on_border[i]);
        } else {
            final_id[i] = final_id[root];  // root < i: already numbered
        }
        sum[final_id[i]] += acc[i];
        sum_weight[final_id[i]] += weight[i];
    }
    m.point_radiosity.resize(m.points.size());
    for (std::size_t i = 0; i < m.points.size(); ++i)
        m.point_radiosity[i] =
            (sum_weight[i] > 0.0 ? Vec3d(sum[i] / sum_weight[i]) : Vec3d::Zero())
                .cast<float>();
    for (std::size_t c = 0; c < m.cells.size(); ++c)
        for (int k = 0; k < sol.elements[m.leaves[c]].count; ++k)
            m.cells[c][k] = final_id[m.cells[c][k]];
    for (Constraint& r : constraints) {
        r.q = final_id[r.q];
        r.a = final_id[r.a];
        r.b = final_id[r.b];
    }

    // T-vertices across patches: border points of a surface inside a border
    // edge of another of its patches' leaves
    std::vector<double> lengths;
    struct BorderEdge {
        std::uint32_t a, b, patch;
    };
    std::vector<BorderEdge> edges;
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
        const Element& e = sol.elements[m.leaves[c]];
        const int n = sol.patches[e.patch].count;
        for (int k = 0; k < e.count; ++k) {
            const int k1 = (k + 1) % e.count;
            if ((border_sides(e.pu[k], e.pv[k], n) &
                 border_sides(e.pu[k1], e.pv[k1], n)) == 0)
                continue;
            edges.push_back({m.cells[c][k], m.cells[c][k1], e.patch});
            lengths.push_back((e.v[k1] - e.v[k]).norm());
        }
    }
    if (!edges.empty()) {
        std::vector<double> sorted = lengths;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2,
                         sorted.end());
        const double cell = std::max(sorted[sorted.size() / 2], 4.0 * tol);
        PointGrid grid(cell);
        for (std::uint32_t i = 0; i < m.points.size(); ++i)
            if (point_on_border[i]) grid.insert(m.points[i], i);
        std::vector<std::size_t> seen(m.points.size(), 0);
        for (std::size_t k = 0; k < edges.size(); ++k) {
            const BorderEdge& be = edges[k];
            const Vec3d a = m.points[be.a].cast<double>(),
                        d = m.points[be.b].cast<double>() - a;
            const double len = lengths[k];
            if (!(len > 2.0 * tol)) continue;
            const int steps = static_cast<int>(std::ceil(2.0 * len / cell));
            for (int s = 0; s <= steps; ++s) {
                const Vec3 x = (a + (static_cast<double>(s) / steps) * d).cast<float>();
                grid.near(x, [&](std::uint32_t q) {
                    if (seen[q] == k + 1 || q == be.a || q == be.b) return;
                    seen[q] = k + 1;
                    if (!same_surface(sol.patches[be.patch], sol.patches[point_patch[q]]))
                        return;
                    const Vec3d aq = m.points[q].cast<double>() - a;
                    const double t = aq.dot(d) / (len * len);
                    if (t * len <= tol || (1.0 - t) * len <= tol) return;
                    if ((aq - t * d).norm() > tol) return;
                    constraints.push_back({q, be.a, be.b, static_cast<float>(t), len});
                });
            }
        }
    }

    // T-vertex values, longest edges first: in a quadtree the ends of an edge
    // are final when it comes (a point inside an edge is a corner of shorter
    // edges only), so one pass settles them. Where two patches' subdivisions
    // do not nest the constraints chain across the border; further passes
    // (Gauss–Seidel) settle those to a relative change of 1e-6
    std::stable_sort(
        constraints.begin(), constraints.end(),
        [](const Constraint& x, const Constraint& y) { return x.length > y.length; });
    std::vector<Vec3>& value = m.point_radiosity;
    float scale = 0.0f;
    for (const Vec3& v : value) scale = std::max(scale, v.maxCoeff());
    for (int pass = 0; pass < 1000 && !constraints.empty(); ++pass) {
        float change = 0.0f;
        for (const Constraint& r : constraints) {
            const Vec3 v = (1.0f - r.t) * value[r.a] + r.t * value[r.b];
            const float size = std::max(v.cwiseAbs().maxCoeff(), 1e-12f * scale);
            change = std::max(change, (v - value[r.q]).cwiseAbs().maxCoeff() / size);
            value[r.q] = v;
        }
        if (change <= 1e-6f) break;
    }
    return m;
}

}  // namespace radiosity
