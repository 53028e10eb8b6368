#pragma once
// Planar polygon helpers shared by the loaders, the solver's patches, the
// Embree scene and the oracles: ear-clipping triangulation and convexity.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "lcts/geometry/primitives.h"

namespace lcts {

/// Triangulation of a polygon's vertex loop by ear clipping in the plane of
/// coordinates (axis_u, axis_v): index triples into `verts`, counter-clockwise
/// or clockwise as the input. Never a fan for concave input; zero-area ears
/// are omitted, so a degenerate polygon may give fewer than n − 2 triangles.
std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(std::span<const Vec3> verts,
                                                              int axis_u, int axis_v);

/// True when the planar vertex loop turns the same way about `normal` at
/// every corner: no corner turns against it by more than `tolerance` ×
/// |edge in| · |edge out| · |normal| (0: strictly; collinear corners pass).
bool is_convex_polygon(std::span<const Vec3> verts, const Vec3d& normal,
                       double tolerance = 0.0);

/// True for convex primitives (spheres, triangles, convex polygons and
/// patches): termination-object candidates (§4.3.2 condition 2).
bool is_convex_primitive(const Geometry& geometry, std::uint32_t prim);

}  // namespace lcts
