#pragma once
// The exact unoccluded form factor between two planar polygons, from the
// double contour integral that Stokes' theorem makes of the area integral:
//   A_a F_ab = (1/2π) ∮_a ∮_b ln r  dx_a · dx_b
// (each polygon first clipped to the half-space in front of the other). The
// inner integral along an edge has a closed form; the outer one is adaptive
// Gauss–Legendre quadrature, split where the edges come closest, so pairs that
// share an edge or touch at a vertex (where ln r is singular) converge too.

#include <span>
#include <utility>
#include <vector>

#include "lcts/geometry/vec.h"

namespace lcts {

/// Options of the contour quadrature.
struct ContourOptions {
    /// Absolute tolerance on A_a F_ab relative to the squared size of the pair
    /// (the largest extent of both polygons' bounding box); the default gives
    /// about 1e-10 on F for polygons of comparable size.
    double tolerance = 1e-12;
    int max_depth = 40;  ///< bisection depth of the outer quadrature, >= 0
};

/// A_a F_ab: the exchange area (area × form factor) from planar polygon `a`
/// to planar polygon `b`, without occlusion. Vertices are in order,
/// counter-clockwise about each polygon's front side (the right-hand normal
/// of the vertex order, Newell's). Only the part of each polygon in front of
/// the other's plane counts; coplanar polygons, polygons back to back, and
/// zero-area input give 0. Symmetric: exchange_area(a, b) == exchange_area(b,
/// a) up to rounding (reciprocity). Convex polygons are exact; concave ones are
/// exact unless the other polygon's plane cuts them. Finite for pairs that
/// share an edge or a vertex or touch.
double polygon_exchange_area(std::span<const Vec3d> a, std::span<const Vec3d> b,
                             const ContourOptions& options = {});

/// The parts of planar polygons `a` and `b` that can exchange radiation: each
/// clipped to the closed half-space in front of the other's plane (through
/// its vertex centroid, normal as in polygon_exchange_area). Either may come
/// back with fewer than 3 vertices (nothing in front); a degenerate polygon
/// gives two empty parts.
std::pair<std::vector<Vec3d>, std::vector<Vec3d>> exchanging_parts(
    std::span<const Vec3d> a, std::span<const Vec3d> b);

/// F_ab = polygon_exchange_area(a, b) / area(a); 0 for a zero-area `a`.
double polygon_form_factor(std::span<const Vec3d> a, std::span<const Vec3d> b,
                           const ContourOptions& options = {});

/// The area of a planar polygon (half its Newell normal's length).
double polygon_area(std::span<const Vec3d> poly);

/// The Newell normal of a closed polygon in double precision (length: twice
/// the area for planar polygons; zero for degenerate input).
Vec3d newell_normal_d(std::span<const Vec3d> poly);

}  // namespace lcts
