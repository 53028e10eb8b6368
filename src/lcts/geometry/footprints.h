#pragma once
// Contact: the footprints that solids standing on a plane cover on it (a box
// without a bottom face standing on a floor hides the floor under it), and
// what they leave open of a primitive.

#include <cstdint>
#include <vector>

#include "lcts/geometry/primitives.h"

namespace lcts {

/// The length within which contact is decided in `geometry`: 1e-6 of its
/// largest extent (which vertices lie in a plane, which edges meet, which
/// faces are back-to-back twins).
double contact_tolerance(const Geometry& geometry);

/// Finds footprints on the planes of a geometry's primitives. Holds a uniform
/// grid of the primitives' bounds: one query visits the primitives near the
/// primitive and near the ends of the chains it follows. A footprint that
/// covers the whole primitive without crossing its bounds is not found (such
/// a primitive receives no light and reflects none, so it costs no energy).
/// Not thread-safe (queries share scratch space).
class FootprintFinder {
  public:
    /// `geometry` must outlive the finder. `tolerance` (length) decides which
    /// vertices lie in a plane and which edges meet.
    FootprintFinder(const Geometry& geometry, double tolerance);

    /// The regions of the plane of planar primitive `prim` (its front side)
    /// that solids resting on it cover: closed loops, counter-clockwise about
    /// the plane's normal, each chained from the bottom edges of faces that
    /// stand on the plane (an edge within the tolerance of it, every other
    /// vertex in front) and enclosing the side those faces turn their backs
    /// to. Chains that do not close and loops around the free side (the walls
    /// of a room around its floor) are no footprints. Only triangles and
    /// polygons count; spheres and cones never rest. Loops come in the order
    /// of the least primitive id among their faces. Empty for a sphere or
    /// cone `prim`.
    std::vector<std::vector<Vec3>> resting_on(std::uint32_t prim);

    /// The convex pieces of triangle or polygon `prim` that no footprint
    /// resting on it covers, counter-clockwise about its normal: the
    /// primitive itself when nothing rests on it (a concave polygon
    /// ear-clipped into triangles), else what subtract_convex_polygons leaves
    /// of it around the footprints (concave ones ear-clipped), at this
    /// finder's tolerance. Empty for a sphere or cone.
    std::vector<std::vector<Vec3d>> open_pieces(std::uint32_t prim);

  private:
    struct Edge {
        Vec3 a, b;  // the covered side on the left, about the plane's normal
        std::uint32_t prim;
        bool used = false;
    };
    struct Plane {
        Vec3d normal, origin;
        std::uint32_t prim;  // the primitive the plane is of
    };
    // Appends the bottom edges of faces standing on `plane` among the
    // primitives in the grid cells `box` overlaps that this query has not
    // visited yet.
    void collect(const Aabb& box, const Plane& plane, std::vector<Edge>& edges);
    /// The grid cell, along `axis`, of coordinate `x` (clamped to the grid).
    int cell(double x, int axis) const;

    const Geometry& m_geometry;
    double m_tolerance;
    Aabb m_box;
    int m_cells = 1;  // per axis
    std::vector<std::vector<std::uint32_t>> m_grid;
    std::vector<std::uint32_t> m_stamp;  // last query that visited a primitive
    std::uint32_t m_query = 0;
};

}  // namespace lcts
