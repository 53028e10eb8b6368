#pragma once
// The leaf elements of a solution as a mesh: one shared vertex pool per
// patch, with crack-free vertex radiosity.

#include <array>
#include <cstdint>
#include <vector>

#include "radiosity/solver.h"

namespace radiosity {

/// The leaf elements as a mesh with one shared vertex pool per patch.
/// Vertex radiosity is the area-weighted mean of the incident leaves; T-vertices
/// (a vertex inside a neighbouring leaf's edge) take the linear interpolation of
/// that edge's end values, coarsest edges first, so Gouraud shading has no
/// cracks.
struct LeafMesh {
    std::vector<lcts::Vec3> points;
    std::vector<lcts::Vec3> point_radiosity;
    std::vector<std::uint32_t> leaves;                ///< element id per cell
    std::vector<std::array<std::uint32_t, 4>> cells;  ///< point ids (count of the leaf)
    /// Cell index per element id (−1 for interior elements).
    std::vector<std::int32_t> cell_of_element;
};

LeafMesh build_leaf_mesh(const Solution& sol);

}  // namespace radiosity
