#pragma once
// Planar polygon helpers shared by the loaders, the solver's patches, the
// Embree scene and the oracles: ear-clipping triangulation, convexity and
// convex polygon subtraction.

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

/// poly \ cut as convex pieces: `poly` and `cut` are convex planar loops in
/// (about) the same plane, counter-clockwise about unit `normal`. `poly` is
/// split along the lines of `cut`'s edges in order, each piece outside one
/// edge line and inside the ones before it; the part inside every line (poly ∩
/// cut) is dropped. Pieces are convex, counter-clockwise about `normal`, do not
/// overlap, and tile poly \ cut. Vertices within `tolerance` (length) of a
/// line count as on it, and pieces narrower than `tolerance` are omitted; when
/// poly ∩ cut is that thin, the result is `poly` itself. Corners of `cut`
/// within `tolerance` of the one before are taken as one; a degenerate `cut`
/// (fewer than 3 corners) removes nothing.
std::vector<std::vector<Vec3d>> subtract_convex_polygon(std::span<const Vec3d> poly,
                                                        std::span<const Vec3d> cut,
                                                        const Vec3d& normal,
                                                        double tolerance);

/// `pieces` less every polygon of `cuts`: subtract_convex_polygon of each cut
/// in turn from every piece left (same conventions and tolerance).
std::vector<std::vector<Vec3d>> subtract_convex_polygons(
    std::vector<std::vector<Vec3d>> pieces, std::span<const std::vector<Vec3d>> cuts,
    const Vec3d& normal, double tolerance);

/// Convex pieces of one planar region (counter-clockwise about unit `normal`,
/// not overlapping, as subtract_convex_polygons leaves them) merged two at a
/// time wherever they share a whole edge (both ends within `tolerance`) and
/// their union is convex, until no such pair is left; vertices the merge
/// leaves collinear (within `tolerance` of the line through their
/// neighbours) are dropped. The pieces cover the same region.
std::vector<std::vector<Vec3d>> merge_convex_pieces(
    std::vector<std::vector<Vec3d>> pieces, const Vec3d& normal, double tolerance);

/// Writes to `out` (not aliasing `poly`) the part of polygon `poly` where
/// n·(x − o) >= 0 (Sutherland–Hodgman): for a convex polygon, a convex polygon
/// (fewer than three vertices when nothing is left).
void clip_polygon_front(std::span<const Vec3d> poly, const Vec3d& n, const Vec3d& o,
                        std::vector<Vec3d>& out);

/// The vertex loop of a triangle, polygon or patch primitive (a triangle's
/// corners as v0, v0 + e1, v0 + e2); empty for spheres and cones.
std::vector<Vec3> vertex_loop(const Geometry& geometry, std::uint32_t prim);

/// True for convex primitives (spheres, triangles, convex polygons and
/// patches): termination-object candidates (§4.3.2 condition 2).
bool is_convex_primitive(const Geometry& geometry, std::uint32_t prim);

}  // namespace lcts
