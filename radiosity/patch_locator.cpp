#include "radiosity/patch_locator.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace radiosity {
namespace {

// Primitives with at most this many patches are scanned whole.
constexpr std::uint32_t kGridMinPatches = 16;
constexpr int kMaxCellsPerAxis = 1024;

int cell_index(float x, float origin, float inv_size, int count) {
    const float c = (x - origin) * inv_size;
    if (!(c > 0.0f)) return 0;  // also NaN
    return c < static_cast<float>(count - 1) ? static_cast<int>(c) : count - 1;
}

}  // namespace

PatchLocator::PatchLocator(std::span<const InputPatch> patches, std::size_t prim_count)
    : m_prim_begin(prim_count + 1, 0), m_grid_of(prim_count, -1) {
    for (const InputPatch& p : patches) ++m_prim_begin[p.prim + 1];
    for (std::size_t i = 0; i < prim_count; ++i) m_prim_begin[i + 1] += m_prim_begin[i];
    m_prim_ids.resize(patches.size());
    std::vector<std::uint32_t> fill(m_prim_begin.begin(), m_prim_begin.end() - 1);
    for (std::uint32_t k = 0; k < patches.size(); ++k)
        m_prim_ids[fill[patches[k].prim]++] = k;

    m_cell_begin.push_back(0);
    for (std::uint32_t prim = 0; prim < prim_count; ++prim) {
        const std::span<const std::uint32_t> ids = patches_of(prim);
        if (ids.size() <= kGridMinPatches) continue;
        Grid g;
        int drop = 0;
        patches[ids[0]].normal.cwiseAbs().maxCoeff(&drop);
        g.axis_u = (drop + 1) % 3;
        g.axis_v = (drop + 2) % 3;
        // A patch's box in the plane axes: lo_u, hi_u, lo_v, hi_v.
        auto box_of = [&](const InputPatch& p) {
            std::array<float, 4> b{lcts::kInfinity, -lcts::kInfinity, lcts::kInfinity,
                                   -lcts::kInfinity};
            for (int i = 0; i < p.count; ++i) {
                const lcts::Vec3& x = p.v[static_cast<std::size_t>(i)];
                b = {std::min(b[0], x[g.axis_u]), std::max(b[1], x[g.axis_u]),
                     std::min(b[2], x[g.axis_v]), std::max(b[3], x[g.axis_v])};
            }
            return b;
        };
        float lo_u = lcts::kInfinity, lo_v = lcts::kInfinity;
        float hi_u = -lcts::kInfinity, hi_v = -lcts::kInfinity;
        for (const std::uint32_t k : ids) {
            const std::array<float, 4> b = box_of(patches[k]);
            lo_u = std::min(lo_u, b[0]);
            hi_u = std::max(hi_u, b[1]);
            lo_v = std::min(lo_v, b[2]);
            hi_v = std::max(hi_v, b[3]);
        }
        const float pad = 1e-4f * std::max(hi_u - lo_u, hi_v - lo_v);
        if (!(pad > 0.0f) || !std::isfinite(pad)) continue;
        lo_u -= pad;
        lo_v -= pad;
        hi_u += pad;
        hi_v += pad;
        // About one cell per patch, the cells about square.
        const double n = static_cast<double>(ids.size());
        const double aspect = static_cast<double>(hi_u - lo_u) / (hi_v - lo_v);
        g.nu = std::clamp(static_cast<int>(std::ceil(std::sqrt(n * aspect))), 1,
                          kMaxCellsPerAxis);
        g.nv = std::clamp(static_cast<int>(std::ceil(n / g.nu)), 1, kMaxCellsPerAxis);
        g.u0 = lo_u;
        g.v0 = lo_v;
        g.inv_du = static_cast<float>(g.nu) / (hi_u - lo_u);
        g.inv_dv = static_cast<float>(g.nv) / (hi_v - lo_v);
        g.first_cell = static_cast<std::uint32_t>(m_cell_begin.size() - 1);

        // Each patch goes into every cell its padded box overlaps, in patch
        // order: count, then fill.
        const auto cells =
            static_cast<std::size_t>(g.nu) * static_cast<std::size_t>(g.nv);
        std::vector<std::array<int, 4>> range(ids.size());
        std::vector<std::uint32_t> count(cells + 1, 0);
        for (std::size_t j = 0; j < ids.size(); ++j) {
            const std::array<float, 4> b = box_of(patches[ids[j]]);
            range[j] = {cell_index(b[0] - pad, g.u0, g.inv_du, g.nu),
                        cell_index(b[1] + pad, g.u0, g.inv_du, g.nu),
                        cell_index(b[2] - pad, g.v0, g.inv_dv, g.nv),
                        cell_index(b[3] + pad, g.v0, g.inv_dv, g.nv)};
            for (int cv = range[j][2]; cv <= range[j][3]; ++cv)
                for (int cu = range[j][0]; cu <= range[j][1]; ++cu)
                    ++count[static_cast<std::size_t>(cv * g.nu + cu) + 1];
        }
        for (std::size_t c = 0; c < cells; ++c) count[c + 1] += count[c];
        const std::size_t base = m_cell_ids.size();
        m_cell_ids.resize(base + count[cells]);
        std::vector<std::uint32_t> next(count.begin(), count.end() - 1);
        for (std::size_t j = 0; j < ids.size(); ++j)
            for (int cv = range[j][2]; cv <= range[j][3]; ++cv)
                for (int cu = range[j][0]; cu <= range[j][1]; ++cu)
                    m_cell_ids[base + next[static_cast<std::size_t>(cv * g.nu + cu)]++] =
                        ids[j];
        for (std::size_t c = 1; c <= cells; ++c)
            m_cell_begin.push_back(static_cast<std::uint32_t>(base + count[c]));
        m_grid_of[prim] = static_cast<std::int32_t>(m_grids.size());
        m_grids.push_back(g);
    }
}

std::span<const std::uint32_t> PatchLocator::patches_of(std::uint32_t prim) const {
    return std::span<const std::uint32_t>(m_prim_ids)
        .subspan(m_prim_begin[prim], m_prim_begin[prim + 1] - m_prim_begin[prim]);
}

std::span<const std::uint32_t> PatchLocator::near(std::uint32_t prim,
                                                  const lcts::Vec3& x) const {
    const std::int32_t gi = m_grid_of[prim];
    if (gi < 0) return patches_of(prim);
    const Grid& g = m_grids[static_cast<std::size_t>(gi)];
    const int cu = cell_index(x[g.axis_u], g.u0, g.inv_du, g.nu);
    const int cv = cell_index(x[g.axis_v], g.v0, g.inv_dv, g.nv);
    const std::size_t c = g.first_cell + static_cast<std::size_t>(cv * g.nu + cu);
    return std::span<const std::uint32_t>(m_cell_ids)
        .subspan(m_cell_begin[c], m_cell_begin[c + 1] - m_cell_begin[c]);
}

}  // namespace radiosity
