#pragma once
// Contact: the footprints that solids standing on a plane cover on it (a box
// without a bottom face standing on a floor hides the floor under it).

#include <cstdint>
#include <vector>

#include "lcts/geometry/primitives.h"

namespace radiosity {

/// The regions of the plane of planar primitive `prim` (its front side) that
/// solids resting on it cover: closed loops, counter-clockwise about the
/// plane's normal, each chained from the bottom edges of faces that stand on
/// the plane (an edge within `tolerance` of it, every other vertex in front)
/// and enclosing the side those faces turn their backs to. Chains that do not
/// close and loops around the free side (the walls of a room around its floor)
/// are no footprints. Only triangles and polygons count; spheres and cones
/// never rest. Empty for a non-planar-primitive `prim`.
std::vector<std::vector<lcts::Vec3>> resting_footprints(const lcts::Geometry& geometry,
                                                         std::uint32_t prim,
                                                         double tolerance);

}  // namespace radiosity
