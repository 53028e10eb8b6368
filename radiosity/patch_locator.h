#pragma once
// Which input patches of a primitive may hold a point on it: a uniform grid
// per primitive over its patches' boxes, for primitives cut into many patches
// (a floor around thousands of footprints).

#include <cstdint>
#include <span>
#include <vector>

#include "lcts/geometry/vec.h"
#include "radiosity/patches.h"

namespace radiosity {

class PatchLocator {
  public:
    /// Indexes `patches` (each names its primitive) for `prim_count` primitives.
    PatchLocator(std::span<const InputPatch> patches, std::size_t prim_count);

    /// Every patch of `prim`, in patch order.
    std::span<const std::uint32_t> patches_of(std::uint32_t prim) const;

    /// A subset of patches_of(prim), in patch order, holding every patch whose
    /// box (grown by 1e-4 of the primitive's extent, so a point a rounding
    /// error off the plane still counts) contains `x`.
    std::span<const std::uint32_t> near(std::uint32_t prim, const lcts::Vec3& x) const;

  private:
    // The grid of one primitive over its patches' boxes, in two coordinate
    // axes spanning its plane; cells row-major, each a range of m_cell_ids.
    struct Grid {
        int axis_u = 0, axis_v = 1, nu = 0, nv = 0;
        float u0 = 0, v0 = 0, inv_du = 0, inv_dv = 0;
        std::uint32_t first_cell = 0;  // into m_cell_begin
    };
    std::vector<std::uint32_t> m_prim_begin, m_prim_ids;  // patches per primitive
    std::vector<std::int32_t> m_grid_of;                  // per primitive, -1: none
    std::vector<Grid> m_grids;
    std::vector<std::uint32_t> m_cell_begin, m_cell_ids;
};

}  // namespace radiosity
