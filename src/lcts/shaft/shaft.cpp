#include "lcts/shaft/shaft.h"

#include <algorithm>
#include <cmath>

#include "lcts/geometry/primitives.h"

namespace lcts {
namespace {

std::vector<Vec3d> to_double(std::span<const Vec3> pts) {
    std::vector<Vec3d> out;
    out.reserve(pts.size());
    for (const Vec3& p : pts) out.push_back(p.cast<double>());
    return out;
}

void to_double(std::span<const Vec3> pts, std::vector<Vec3d>& out) {
    out.clear();
    for (const Vec3& p : pts) out.push_back(p.cast<double>());
}

// Tolerance for "on the plane": the polygons' float vertices are planar only up
// to rounding, so it scales with both the extent and the magnitude of the
// coordinates.
double tolerance_of(const std::vector<Vec3d>& pts) {
    Vec3d lo = pts[0], hi = pts[0];
    double magnitude = 0.0;
    for (const Vec3d& p : pts) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
        magnitude = std::max(magnitude, p.cwiseAbs().maxCoeff());
    }
    return 1e-6 * std::max({(hi - lo).norm(), magnitude, 1e-30});
}

// Adds the plane through a, b, c if every point lies on one side of it (within
// `tol`), oriented so that the points are inside; skips duplicates.
void add_supporting_plane(const Vec3d& a, const Vec3d& b, const Vec3d& c,
                          const std::vector<Vec3d>& pts, double tol,
                          std::vector<Plane>& planes) {
    Vec3d n = (b - a).cross(c - a);
    const double len = n.norm();
    if (len <= 1e-6 * tol * tol) return;  // collinear
    n /= len;
    double d = n.dot(a);
    bool above = false, below = false;
    for (const Vec3d& p : pts) {
        const double s = n.dot(p) - d;
        above = above || s > tol;
        below = below || s < -tol;
        if (above && below) return;
    }
    if (above) {
        n = -n;
        d = -d;
    }
    // Move the plane onto the outermost point so that every point is inside.
    for (const Vec3d& p : pts) d = std::max(d, n.dot(p));
    for (const Plane& q : planes)
        if (q.n.dot(n) > 1.0 - 1e-12 && std::abs(q.d - d) <= tol) return;
    planes.push_back({n, d});
}

}  // namespace

Shaft::Shaft(const Aabb& box, std::span<const Plane> planes, double margin) {
    assign(box, planes, margin);
}

void Shaft::assign(const Aabb& box, std::span<const Plane> planes, double margin) {
    m_box = box;
    m_planes.assign(planes.begin(), planes.end());
    m_margin = margin;
    const float m = static_cast<float>(margin);
    m_box.lo.array() -= m;
    m_box.hi.array() += m;
    m_abs_normals.clear();
    for (Plane& p : m_planes) {
        p.d += margin;
        m_abs_normals.push_back(p.n.cwiseAbs());
    }
}

ShaftSide Shaft::classify(const Aabb& box) const {
    if ((box.hi.array() < m_box.lo.array()).any() ||
        (box.lo.array() > m_box.hi.array()).any())
        return ShaftSide::Outside;
    bool inside = (box.lo.array() >= m_box.lo.array()).all() &&
                  (box.hi.array() <= m_box.hi.array()).all();
    // The box as centre and half extents (exact in double for a float box):
    // over the box, a plane's distance ranges over distance(centre) ± |n|·half.
    // The near corner decides "outside", the far one "inside".
    const Vec3d lo = box.lo.cast<double>(), hi = box.hi.cast<double>();
    const Vec3d centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    for (std::size_t i = 0; i < m_planes.size(); ++i) {
        const double at_centre = m_planes[i].distance(centre);
        const double reach = m_abs_normals[i].dot(half);
        if (at_centre - reach > 0.0) return ShaftSide::Outside;
        if (at_centre + reach > 0.0) inside = false;
    }
    return inside ? ShaftSide::Inside : ShaftSide::Overlap;
}

bool Shaft::contains(const Vec3& p) const {
    if (!m_box.contains(p)) return false;
    const Vec3d pd = p.cast<double>();
    for (const Plane& pl : m_planes)
        if (pl.distance(pd) > 0.0) return false;
    return true;
}

void polygon_shaft_into(std::span<const Vec3> p, std::span<const Vec3> q, double margin,
                        Shaft& out) {
    thread_local std::vector<Vec3d> pd, qd, all;
    thread_local std::vector<Plane> planes;
    to_double(p, pd);
    to_double(q, qd);
    all = pd;
    all.insert(all.end(), qd.begin(), qd.end());
    const double tol = tolerance_of(all);
    planes.clear();

    // Each polygon's own plane, when the other lies on one side of it.
    add_supporting_plane(pd[0], pd[1], pd[2], all, tol, planes);
    add_supporting_plane(qd[0], qd[1], qd[2], all, tol, planes);
    // Planes through an edge of one polygon and a vertex of the other.
    auto edge_vertex_planes = [&](const std::vector<Vec3d>& a,
                                  const std::vector<Vec3d>& b) {
        for (size_t i = 0; i < a.size(); ++i) {
            const Vec3d& e0 = a[i];
            const Vec3d& e1 = a[(i + 1) % a.size()];
            for (const Vec3d& v : b) add_supporting_plane(e0, e1, v, all, tol, planes);
        }
    };
    edge_vertex_planes(pd, qd);
    edge_vertex_planes(qd, pd);

    // Coplanar polygons: the hull is flat; add its side planes, perpendicular
    // to the common plane through each pair of points that supports the hull.
    const Vec3d normal = newell_normal(p).normalized();
    bool coplanar = true;
    for (const Vec3d& v : qd) coplanar &= std::abs(normal.dot(v - pd[0])) <= tol;
    if (coplanar) {
        for (size_t i = 0; i < all.size(); ++i)
            for (size_t j = i + 1; j < all.size(); ++j)
                add_supporting_plane(all[i], all[j], Vec3d(all[i] + normal), all, tol,
                                     planes);
    }

    Aabb box;
    for (const Vec3& v : p) box.extend(v);
    for (const Vec3& v : q) box.extend(v);
    out.assign(box, planes, margin);
}

Shaft polygon_shaft(std::span<const Vec3> p, std::span<const Vec3> q, double margin) {
    Shaft shaft;
    polygon_shaft_into(p, q, margin, shaft);
    return shaft;
}

Shaft box_shaft(const Aabb& a, const Aabb& b, double margin) {
    Aabb box = a;
    box.extend(b);
    // Which box is extreme on each face (0: a, 1: b, -1: both).
    auto extreme = [&](int axis, int side) {
        const float va = side == 0 ? a.lo[axis] : a.hi[axis];
        const float vb = side == 0 ? b.lo[axis] : b.hi[axis];
        if (va == vb) return -1;
        return (side == 0) == (va < vb) ? 0 : 1;
    };
    const Vec3d ca = a.center().cast<double>(), cb = b.center().cast<double>();
    std::vector<Plane> planes;
    for (int i = 0; i < 3; ++i) {
        for (int j = i + 1; j < 3; ++j) {
            for (int si = 0; si < 2; ++si) {
                for (int sj = 0; sj < 2; ++sj) {
                    const int ei = extreme(i, si), ej = extreme(j, sj);
                    if (ei < 0 || ej < 0 || ei == ej) continue;
                    // The edge of each box at faces (i, si) and (j, sj).
                    auto corner = [&](const Aabb& bx) {
                        return Eigen::Vector2d(si ? bx.hi[i] : bx.lo[i],
                                               sj ? bx.hi[j] : bx.lo[j]);
                    };
                    const Eigen::Vector2d pa = corner(a), pb = corner(b);
                    const Eigen::Vector2d dir = pb - pa;
                    Eigen::Vector2d n2(dir.y(), -dir.x());
                    if (n2.norm() == 0.0) continue;
                    n2.normalize();
                    Vec3d n = Vec3d::Zero();
                    n[i] = n2.x();
                    n[j] = n2.y();
                    double d = n2.dot(pa);
                    // Orient outward: the boxes' centres are inside.
                    if (n.dot(ca) > d || n.dot(cb) > d) {
                        n = -n;
                        d = -d;
                    }
                    planes.push_back({n, d});
                }
            }
        }
    }
    return Shaft(box, std::move(planes), margin);
}

std::vector<std::pair<Vec3, Vec3>> boundary_segments(std::span<const Vec3> p,
                                                     std::span<const Vec3> q) {
    std::vector<std::pair<Vec3, Vec3>> segments;
    segments.reserve(p.size() * q.size());
    for (const Vec3& a : p)
        for (const Vec3& b : q) segments.emplace_back(a, b);
    return segments;
}

bool polygons_face_each_other(std::span<const Vec3> p, std::span<const Vec3> q) {
    const Vec3d np = newell_normal(p), nq = newell_normal(q);
    if (np.squaredNorm() == 0.0 || nq.squaredNorm() == 0.0) return false;
    const Vec3d up = np.normalized(), uq = nq.normalized();
    std::vector<Vec3d> all = to_double(p);
    for (const Vec3& v : q) all.push_back(v.cast<double>());
    const double tol = tolerance_of(all);
    const Vec3d p0 = p[0].cast<double>(), q0 = q[0].cast<double>();
    bool q_in_front = false, p_in_front = false;
    for (const Vec3& v : q) q_in_front |= up.dot(v.cast<double>() - p0) > tol;
    for (const Vec3& v : p) p_in_front |= uq.dot(v.cast<double>() - q0) > tol;
    return q_in_front && p_in_front;
}

bool primitive_plane(const Geometry& g, std::uint32_t prim, Plane& plane) {
    switch (g.type(prim)) {
        case PrimType::Triangle: {
            const Triangle& t = g.triangle(prim);
            const Vec3d n = t.e1.cast<double>().cross(t.e2.cast<double>());
            if (n.squaredNorm() == 0.0) return false;
            plane.n = n.normalized();
            plane.d = plane.n.dot(t.v0.cast<double>());
            return true;
        }
        case PrimType::Polygon:
        case PrimType::Patch: {
            const Polygon& p = g.polygon(prim);
            plane.n = p.normal.cast<double>();
            plane.d = p.d;
            return true;
        }
        default:
            return false;
    }
}

bool hull_misses_plane(const Geometry& g, std::uint32_t prim, std::span<const Vec3> a,
                       std::span<const Vec3> b, double margin) {
    Plane plane;
    if ((a.empty() && b.empty()) || !primitive_plane(g, prim, plane)) return false;
    bool above = true, below = true;
    for (const std::span<const Vec3> end : {a, b})
        for (const Vec3& p : end) {
            const double s = plane.distance(p.cast<double>());
            above = above && s > margin;
            below = below && s < -margin;
        }
    return above || below;
}

double shaft_margin(const Aabb& bounds) {
    const double magnitude = bounds.empty() ? 1.0
                                            : std::max(bounds.lo.cwiseAbs().maxCoeff(),
                                                       bounds.hi.cwiseAbs().maxCoeff()) +
                                                  bounds.extent().norm();
    return 1e-5 * magnitude;
}

}  // namespace lcts
