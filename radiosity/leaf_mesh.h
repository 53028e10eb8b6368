#pragma once
// The leaf elements of a solution as a mesh for display, with vertex
// radiosity that is continuous within a patch and across the borders of
// neighbouring patches of one flat surface.

#include <array>
#include <cstdint>
#include <vector>

#include "radiosity/solver.h"

namespace radiosity {

/// The leaf elements as a mesh: one cell per leaf (its 3 or 4 corners), and
/// one point per corner position of a surface, where a surface is the patches
/// of one material whose normals agree within kSurfaceAngleDegrees (corners
/// closer than kPointTolerance of the scene's extent are one point).
/// Vertex radiosity is the area-weighted mean of the leaves incident at the
/// point over all those patches. A T-vertex (a point inside an edge of a leaf
/// of the same patch or of another patch of the surface) takes the linear
/// interpolation of that edge's end values instead, longest edges first, so
/// that Gouraud shading shows neither cracks nor seams at patch borders.
/// Only these display values are made here; the leaves' radiosity is not
/// changed.
struct LeafMesh {
    std::vector<lcts::Vec3> points;
    std::vector<lcts::Vec3> point_radiosity;
    std::vector<std::uint32_t> leaves;                ///< element id per cell
    std::vector<std::array<std::uint32_t, 4>> cells;  ///< point ids (count of the leaf)
    /// Cell index per element id (−1 for interior elements).
    std::vector<std::int32_t> cell_of_element;
};

/// Largest angle between the normals of two patches of one surface, degrees.
inline constexpr double kSurfaceAngleDegrees = 1.0;
/// Distance below which corners are one point and a point lies on an edge,
/// relative to the diagonal of the patches' bounding box.
inline constexpr double kPointTolerance = 1e-5;

LeafMesh build_leaf_mesh(const Solution& sol);

}  // namespace radiosity
