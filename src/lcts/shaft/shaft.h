#pragma once
// Shafts between two convex planar polygons (Haines & Wallace 1991/1994):
// the tight polygon-to-polygon shaft (the convex hull of both polygons as a
// set of planes) and the box shaft between their bounding boxes. Both classify
// points and boxes, and give the boundary segments between the polygons.

#include <span>
#include <utility>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/geometry/vec.h"

namespace lcts {

/// Half-space n·x <= d, in double precision (n unit length).
struct Plane {
    Vec3d n;
    double d;
    double distance(const Vec3d& p) const { return n.dot(p) - d; }
};

/// The plane of planar primitive `prim` as its intersection routine uses it,
/// in double (unit normal); false for other primitives and degenerate
/// triangles.
bool primitive_plane(const Geometry& g, std::uint32_t prim, Plane& plane);

/// The margin of a scene's shaft tests, from its bounds: 1e-5 of its
/// magnitude, far above the float rounding of coordinates (~1e-7 relative)
/// and far below any feature a scene resolves.
double shaft_margin(const Aabb& bounds);

/// True when `prim` is planar and every corner of both ends `a` and `b` lies on
/// one side of its plane, farther than `margin`: no segment inside the convex
/// hull of the two ends meets it.
bool hull_misses_plane(const Geometry& g, std::uint32_t prim, std::span<const Vec3> a,
                       std::span<const Vec3> b, double margin);

/// Where a box lies relative to a shaft.
enum class ShaftSide { Outside, Overlap, Inside };

/// A convex region given by an extent box and half-spaces. Classification is
/// conservative: every plane is pushed outward by `margin` (scene units), so a
/// box that touches the region, even within rounding, is never Outside.
class Shaft {
  public:
    Shaft() = default;
    Shaft(const Aabb& box, std::span<const Plane> planes, double margin);
    /// Makes this the shaft Shaft(box, planes, margin), reusing its storage.
    void assign(const Aabb& box, std::span<const Plane> planes, double margin);

    const Aabb& box() const { return m_box; }
    std::span<const Plane> planes() const { return m_planes; }
    double margin() const { return m_margin; }

    /// Outside if the box misses the extent box or lies beyond any plane;
    /// Inside if it lies within all planes and the extent box; else Overlap.
    ShaftSide classify(const Aabb& box) const;
    /// True if `p` is inside the (margin-enlarged) region.
    bool contains(const Vec3& p) const;

  private:
    Aabb m_box;                   // extent box, enlarged by the margin
    std::vector<Plane> m_planes;  // with d already enlarged by the margin
    std::vector<Vec3d> m_abs_normals;  // |n| per plane, for classify
    double m_margin = 0.0;
};

/// The convex hull of two convex planar polygons P and Q (each >= 3 vertices)
/// as a shaft. Planes: a polygon's own plane when the other polygon lies on one
/// side of it, and every plane through an edge of one polygon and a vertex of
/// the other that leaves both polygons on one side (at most 2·(n_P + n_Q)
/// planes after removing duplicates). Coplanar polygons give the slab of their
/// common plane plus the hull's side planes. `margin` as in Shaft.
Shaft polygon_shaft(std::span<const Vec3> p, std::span<const Vec3> q, double margin);
/// polygon_shaft written to `out`, reusing its storage and per-thread scratch
/// (no allocation once warm).
void polygon_shaft_into(std::span<const Vec3> p, std::span<const Vec3> q, double margin,
                        Shaft& out);

/// Haines–Wallace box shaft between two boxes: their extent box plus, for every
/// pair of extremes on different axes where one box is the extreme on one side
/// and the other box on the other, the plane through the two boxes' edges.
/// No planes when one box contains the other.
Shaft box_shaft(const Aabb& a, const Aabb& b, double margin);

/// The boundary segments of the shaft between P and Q: every vertex of P
/// paired with every vertex of Q, as (point on P, point on Q).
std::vector<std::pair<Vec3, Vec3>> boundary_segments(std::span<const Vec3> p,
                                                     std::span<const Vec3> q);

/// True when the two polygons can exchange light: some part of each lies in
/// front of the other's plane (normals from the vertex order, right-handed).
/// Coplanar polygons and pairs facing away from each other give false.
bool polygons_face_each_other(std::span<const Vec3> p, std::span<const Vec3> q);

}  // namespace lcts
