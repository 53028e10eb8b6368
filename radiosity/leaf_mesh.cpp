#include "radiosity/leaf_mesh.h"

#include <algorithm>
#include <unordered_map>

namespace radiosity {
namespace {

using lcts::Vec3;
using lcts::Vec3d;

std::uint64_t param_key(std::uint32_t u, std::uint32_t v) {
    return (static_cast<std::uint64_t>(u) << 32) | v;
}

// T-vertex resolution along the edge a–b of a leaf: every pool vertex at a
// dyadic midpoint of the edge takes the linear interpolation of the ends.
void resolve_edge(std::uint32_t ua, std::uint32_t va, std::uint32_t ub, std::uint32_t vb,
                  const std::unordered_map<std::uint64_t, std::uint32_t>& index,
                  std::vector<Vec3>& value, std::uint32_t ia, std::uint32_t ib) {
    if (((ua + ub) & 1u) != 0 || ((va + vb) & 1u) != 0) return;
    const std::uint32_t um = (ua + ub) / 2, vm = (va + vb) / 2;
    const auto it = index.find(param_key(um, vm));
    if (it == index.end()) return;
    const std::uint32_t im = it->second;
    value[im] = 0.5f * (value[ia] + value[ib]);
    resolve_edge(ua, va, um, vm, index, value, ia, im);
    resolve_edge(um, vm, ub, vb, index, value, im, ib);
}

}  // namespace

LeafMesh build_leaf_mesh(const Solution& sol) {
    LeafMesh m;
    m.leaves = sol.leaves();
    m.cell_of_element.assign(sol.elements.size(), -1);
    m.cells.resize(m.leaves.size());
    std::size_t begin = 0;
    std::vector<Vec3d> acc;
    std::vector<double> weight;
    while (begin < m.leaves.size()) {
        // One patch at a time: leaves() lists them patch by patch.
        const std::uint32_t patch = sol.elements[m.leaves[begin]].patch;
        std::size_t end = begin;
        while (end < m.leaves.size() && sol.elements[m.leaves[end]].patch == patch) ++end;
        const auto offset = static_cast<std::uint32_t>(m.points.size());
        std::unordered_map<std::uint64_t, std::uint32_t> index;
        for (std::size_t c = begin; c < end; ++c) {
            const std::uint32_t id = m.leaves[c];
            const Element& e = sol.elements[id];
            m.cell_of_element[id] = static_cast<std::int32_t>(c);
            for (int k = 0; k < e.count; ++k) {
                const auto [it, fresh] =
                    index.try_emplace(param_key(e.pu[k], e.pv[k]),
                                      static_cast<std::uint32_t>(m.points.size()));
                if (fresh) {
                    m.points.push_back(e.v[k]);
                    acc.emplace_back(Vec3d::Zero());
                    weight.push_back(0.0);
                }
                m.cells[c][k] = it->second;
                acc[it->second] += e.area * e.radiosity.cast<double>();
                weight[it->second] += e.area;
            }
        }
        for (std::size_t i = offset; i < m.points.size(); ++i)
            m.point_radiosity.push_back(
                (weight[i] > 0.0 ? Vec3d(acc[i] / weight[i]) : Vec3d::Zero())
                    .cast<float>());
        // T-vertices: coarsest leaves first (a vertex inside a level-L edge is
        // a corner of finer leaves only, so the edge ends are final).
        std::vector<std::uint32_t> order(end - begin);
        for (std::size_t i = 0; i < order.size(); ++i)
            order[i] = static_cast<std::uint32_t>(begin + i);
        std::stable_sort(
            order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
                return sol.elements[m.leaves[a]].level < sol.elements[m.leaves[b]].level;
            });
        std::unordered_map<std::uint64_t, std::uint32_t> local;
        for (const auto& [key, id] : index) local.emplace(key, id);
        for (std::uint32_t c : order) {
            const Element& e = sol.elements[m.leaves[c]];
            for (int k = 0; k < e.count; ++k) {
                const int k1 = (k + 1) % e.count;
                resolve_edge(e.pu[k], e.pv[k], e.pu[k1], e.pv[k1], local,
                             m.point_radiosity, m.cells[c][k], m.cells[c][k1]);
            }
        }
        begin = end;
    }
    return m;
}

}  // namespace radiosity
