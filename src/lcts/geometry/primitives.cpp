#include "lcts/geometry/primitives.h"

#include <array>
#include <cassert>

namespace lcts {
namespace {

// The float nearest below (above) a double, so that boxes stay conservative.
float round_down(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) > x) f = std::nextafter(f, -kInfinity);
    return f;
}
float round_up(double x) {
    float f = static_cast<float>(x);
    if (static_cast<double>(f) < x) f = std::nextafter(f, kInfinity);
    return f;
}

// The triangle's corners v0, v0 + e1, v0 + e2, exact in double precision.
std::vector<Vec3d> triangle_vertices(const Triangle& t) {
    const Vec3d v0 = t.v0.cast<double>();
    return {v0, v0 + t.e1.cast<double>(), v0 + t.e2.cast<double>()};
}

bool accept(double t, const Ray& ray, float& t_out) {
    const float tf = static_cast<float>(t);
    if (!(tf >= ray.tmin && tf <= ray.tmax)) return false;
    t_out = tf;
    return true;
}

// Roots of a t² + 2 b t + c = 0 in increasing order; returns how many.
int solve_quadratic(double a, double b, double c, double& t0, double& t1) {
    if (a == 0.0) {
        if (b == 0.0) return 0;
        t0 = t1 = -c / (2.0 * b);
        return 1;
    }
    const double disc = b * b - a * c;
    if (disc < 0.0) return 0;
    const double sq = std::sqrt(disc);
    // Numerically stable pair of roots.
    const double q = -(b + std::copysign(sq, b));
    if (q == 0.0) {
        t0 = t1 = 0.0;
        return 2;
    }
    t0 = q / a;
    t1 = c / q;
    if (t0 > t1) std::swap(t0, t1);
    return 2;
}

// Sutherland–Hodgman clipping of a polygon against the six planes of a box.
// Works for concave input: the clipped point set has the right bounds.
Aabb clip_polygon_bounds(std::vector<Vec3d> poly, const Aabb& box) {
    std::vector<Vec3d> next;
    for (int axis = 0; axis < 3 && !poly.empty(); ++axis) {
        for (int side = 0; side < 2 && !poly.empty(); ++side) {
            const double plane = side == 0 ? box.lo[axis] : box.hi[axis];
            auto inside = [&](const Vec3d& p) {
                return side == 0 ? p[axis] >= plane : p[axis] <= plane;
            };
            next.clear();
            for (size_t i = 0; i < poly.size(); ++i) {
                const Vec3d& a = poly[i];
                const Vec3d& b = poly[(i + 1) % poly.size()];
                const bool ina = inside(a), inb = inside(b);
                if (ina) next.push_back(a);
                if (ina != inb) {
                    const double s = (plane - a[axis]) / (b[axis] - a[axis]);
                    Vec3d p = a + s * (b - a);
                    p[axis] = plane;
                    next.push_back(p);
                }
            }
            std::swap(poly, next);
        }
    }
    Aabb out;
    for (const Vec3d& p : poly) {
        out.extend(Vec3(round_down(p.x()), round_down(p.y()), round_down(p.z())));
        out.extend(Vec3(round_up(p.x()), round_up(p.y()), round_up(p.z())));
    }
    return out.intersection(box);
}

}  // namespace

// The triangle and polygon tests below are written out operation by operation
// (products summed left to right, no fused multiply–add: this file is compiled
// with -ffp-contract=off) so that the packet kernel (segment_packet.cpp)
// reproduces them bit for bit in every lane, on every build.

bool intersect(const Triangle& tri, const Ray& ray, float& t) {
    const float dx = ray.dir.x(), dy = ray.dir.y(), dz = ray.dir.z();
    const float ax = tri.e1.x(), ay = tri.e1.y(), az = tri.e1.z();
    const float bx = tri.e2.x(), by = tri.e2.y(), bz = tri.e2.z();
    // Möller–Trumbore: pvec = dir × e2, det = e1 · pvec.
    const float px = dy * bz - dz * by, py = dz * bx - dx * bz, pz = dx * by - dy * bx;
    const float det = ax * px + ay * py + az * pz;
    if (det == 0.0f) return false;
    const float inv = 1.0f / det;
    const float tx = ray.org.x() - tri.v0.x(), ty = ray.org.y() - tri.v0.y(),
                tz = ray.org.z() - tri.v0.z();
    const float u = (tx * px + ty * py + tz * pz) * inv;
    if (!(u >= 0.0f && u <= 1.0f)) return false;
    // qvec = tvec × e1.
    const float qx = ty * az - tz * ay, qy = tz * ax - tx * az, qz = tx * ay - ty * ax;
    const float v = (dx * qx + dy * qy + dz * qz) * inv;
    if (!(v >= 0.0f && u + v <= 1.0f)) return false;
    const float tt = (bx * qx + by * qy + bz * qz) * inv;
    if (!(tt >= ray.tmin && tt <= ray.tmax)) return false;
    t = tt;
    return true;
}

bool intersect(const Polygon& poly, std::span<const Vec3> pool, const Ray& ray,
               float& t) {
    const float nx = poly.normal.x(), ny = poly.normal.y(), nz = poly.normal.z();
    const float denom = nx * ray.dir.x() + ny * ray.dir.y() + nz * ray.dir.z();
    if (denom == 0.0f) return false;
    const float tt =
        (poly.d - (nx * ray.org.x() + ny * ray.org.y() + nz * ray.org.z())) / denom;
    if (!(tt >= ray.tmin && tt <= ray.tmax)) return false;
    const float pu = ray.org[poly.axis_u] + tt * ray.dir[poly.axis_u];
    const float pv = ray.org[poly.axis_v] + tt * ray.dir[poly.axis_v];
    // Crossing-number test in the projection plane (even–odd rule).
    bool inside = false;
    const Vec3* v = pool.data() + poly.first;
    for (std::uint32_t i = 0, j = poly.count - 1; i < poly.count; j = i++) {
        const float ui = v[i][poly.axis_u], vi = v[i][poly.axis_v];
        const float uj = v[j][poly.axis_u], vj = v[j][poly.axis_v];
        if ((vi > pv) != (vj > pv) && pu < (uj - ui) * (pv - vi) / (vj - vi) + ui)
            inside = !inside;
    }
    if (!inside) return false;
    t = tt;
    return true;
}

bool intersect(const Sphere& sphere, const Ray& ray, float& t) {
    const Vec3d oc = (ray.org - sphere.center).cast<double>();
    const Vec3d d = ray.dir.cast<double>();
    const double r = sphere.radius;
    double t0, t1;
    if (solve_quadratic(d.dot(d), oc.dot(d), oc.dot(oc) - r * r, t0, t1) == 0)
        return false;
    return accept(t0, ray, t) || accept(t1, ray, t);
}

bool intersect(const Cone& cone, const Ray& ray, float& t) {
    // Surface: |q⊥ + t d⊥|² = (rb + k (q·w + t d·w))², 0 <= h <= L.
    const Vec3d b = cone.base.cast<double>();
    const Vec3d axis = cone.apex.cast<double>() - b;
    const double len = axis.norm();
    const Vec3d w = axis / len;
    const double k = (static_cast<double>(cone.apex_radius) - cone.base_radius) / len;
    const Vec3d q = ray.org.cast<double>() - b;
    const Vec3d d = ray.dir.cast<double>();
    const double qw = q.dot(w), dw = d.dot(w);
    const Vec3d qp = q - qw * w, dp = d - dw * w;
    const double r0 = cone.base_radius + k * qw;
    double t0, t1;
    const int n = solve_quadratic(dp.dot(dp) - k * k * dw * dw, qp.dot(dp) - k * r0 * dw,
                                  qp.dot(qp) - r0 * r0, t0, t1);
    const std::array<double, 2> roots{t0, t1};
    for (int i = 0; i < n; ++i) {
        const double h = qw + roots[i] * dw;
        if (h < 0.0 || h > len) continue;
        if (cone.base_radius + k * h < 0.0) continue;  // the other nappe
        if (accept(roots[i], ray, t)) return true;
    }
    return false;
}

Vec3d newell_normal(std::span<const Vec3> verts) {
    Vec3d n = Vec3d::Zero();
    for (size_t i = 0; i < verts.size(); ++i) {
        const Vec3d a = verts[i].cast<double>();
        const Vec3d b = verts[(i + 1) % verts.size()].cast<double>();
        n.x() += (a.y() - b.y()) * (a.z() + b.z());
        n.y() += (a.z() - b.z()) * (a.x() + b.x());
        n.z() += (a.x() - b.x()) * (a.y() + b.y());
    }
    return n;
}

std::uint32_t Geometry::add_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    m_refs.push_back(
        {PrimType::Triangle, static_cast<std::uint32_t>(m_triangles.size())});
    m_triangles.push_back({a, b - a, c - a});
    return size() - 1;
}

std::uint32_t Geometry::add_polygon(std::span<const Vec3> verts,
                                    std::span<const Vec3> normals) {
    assert(verts.size() >= 3);
    assert(normals.empty() || normals.size() == verts.size());
    Polygon poly;
    poly.first = static_cast<std::uint32_t>(m_vertices.size());
    poly.count = static_cast<std::uint32_t>(verts.size());
    const Vec3d n = newell_normal(verts).normalized();
    Vec3d centroid = Vec3d::Zero();
    for (const Vec3& v : verts) centroid += v.cast<double>();
    centroid /= static_cast<double>(verts.size());
    poly.normal = n.cast<float>();
    poly.d = static_cast<float>(n.dot(centroid));
    int drop = 0;
    n.cwiseAbs().maxCoeff(&drop);
    poly.axis_u = static_cast<std::uint8_t>((drop + 1) % 3);
    poly.axis_v = static_cast<std::uint8_t>((drop + 2) % 3);
    m_vertices.insert(m_vertices.end(), verts.begin(), verts.end());
    if (normals.empty()) {
        m_normals.insert(m_normals.end(), verts.size(), poly.normal);
    } else {
        for (const Vec3& vn : normals) m_normals.push_back(vn.normalized());
    }
    const PrimType type = normals.empty() ? PrimType::Polygon : PrimType::Patch;
    m_refs.push_back({type, static_cast<std::uint32_t>(m_polygons.size())});
    m_polygons.push_back(poly);
    return size() - 1;
}

std::uint32_t Geometry::add_sphere(const Vec3& center, float radius) {
    m_refs.push_back({PrimType::Sphere, static_cast<std::uint32_t>(m_spheres.size())});
    m_spheres.push_back({center, radius});
    return size() - 1;
}

std::uint32_t Geometry::add_cone(const Vec3& base, float base_radius, const Vec3& apex,
                                 float apex_radius) {
    m_refs.push_back({PrimType::Cone, static_cast<std::uint32_t>(m_cones.size())});
    m_cones.push_back({base, base_radius, apex, apex_radius});
    return size() - 1;
}

std::span<const Vec3> Geometry::polygon_vertices(std::uint32_t prim) const {
    const Polygon& p = polygon(prim);
    return {m_vertices.data() + p.first, p.count};
}

Aabb Geometry::bounds(std::uint32_t prim) const {
    Aabb box;
    switch (type(prim)) {
        case PrimType::Triangle:
            for (const Vec3d& v : triangle_vertices(triangle(prim))) {
                box.extend(Vec3(round_down(v.x()), round_down(v.y()), round_down(v.z())));
                box.extend(Vec3(round_up(v.x()), round_up(v.y()), round_up(v.z())));
            }
            break;
        case PrimType::Polygon:
        case PrimType::Patch:
            for (const Vec3& v : polygon_vertices(prim)) box.extend(v);
            break;
        case PrimType::Sphere: {
            const Sphere& s = sphere(prim);
            box.extend(Vec3(s.center.array() - s.radius));
            box.extend(Vec3(s.center.array() + s.radius));
            break;
        }
        case PrimType::Cone: {
            // Bound of the two end discs: centre ± r·sqrt(1 − w_k²) per axis.
            const Cone& c = cone(prim);
            const Vec3d w = (c.apex - c.base).cast<double>().normalized();
            for (int end = 0; end < 2; ++end) {
                const Vec3d p = (end == 0 ? c.base : c.apex).cast<double>();
                const double r = end == 0 ? c.base_radius : c.apex_radius;
                for (int k = 0; k < 3; ++k) {
                    const double e = r * std::sqrt(std::max(0.0, 1.0 - w[k] * w[k]));
                    box.lo[k] = std::min(box.lo[k], round_down(p[k] - e));
                    box.hi[k] = std::max(box.hi[k], round_up(p[k] + e));
                }
            }
            break;
        }
    }
    return box;
}

Aabb Geometry::clipped_bounds(std::uint32_t prim, const Aabb& box) const {
    switch (type(prim)) {
        case PrimType::Triangle:
            return clip_polygon_bounds(triangle_vertices(triangle(prim)), box);
        case PrimType::Polygon:
        case PrimType::Patch: {
            std::vector<Vec3d> verts;
            for (const Vec3& v : polygon_vertices(prim))
                verts.push_back(v.cast<double>());
            return clip_polygon_bounds(std::move(verts), box);
        }
        case PrimType::Sphere:
        case PrimType::Cone:
            return bounds(prim).intersection(box);
    }
    return {};
}

Vec3 Geometry::normal(std::uint32_t prim, const Vec3& p) const {
    switch (type(prim)) {
        case PrimType::Triangle: {
            const Triangle& t = triangle(prim);
            return t.e1.cross(t.e2).normalized();
        }
        case PrimType::Polygon:
            return polygon(prim).normal;
        case PrimType::Patch: {
            const Polygon& poly = polygon(prim);
            if (poly.count != 3) return poly.normal;
            // Barycentric interpolation of the vertex normals.
            const Vec3* v = m_vertices.data() + poly.first;
            const Vec3* n = m_normals.data() + poly.first;
            const Vec3 e1 = v[1] - v[0], e2 = v[2] - v[0], ep = p - v[0];
            const float d00 = e1.dot(e1), d01 = e1.dot(e2), d11 = e2.dot(e2);
            const float d20 = ep.dot(e1), d21 = ep.dot(e2);
            const float den = d00 * d11 - d01 * d01;
            if (den == 0.0f) return poly.normal;
            const float b1 = (d11 * d20 - d01 * d21) / den;
            const float b2 = (d00 * d21 - d01 * d20) / den;
            const Vec3 s = (1.0f - b1 - b2) * n[0] + b1 * n[1] + b2 * n[2];
            return s.squaredNorm() > 0.0f ? Vec3(s.normalized()) : poly.normal;
        }
        case PrimType::Sphere: {
            const Sphere& s = sphere(prim);
            return (p - s.center).normalized();
        }
        case PrimType::Cone: {
            const Cone& c = cone(prim);
            const Vec3 axis = c.apex - c.base;
            const float len = axis.norm();
            const Vec3 w = axis / len;
            const Vec3 q = p - c.base;
            const Vec3 radial = (q - q.dot(w) * w).normalized();
            const float slope = (c.base_radius - c.apex_radius) / len;
            return (radial + slope * w).normalized();
        }
    }
    return Vec3::UnitZ();
}

Aabb Geometry::bounds() const {
    Aabb box;
    for (std::uint32_t i = 0; i < size(); ++i) box.extend(bounds(i));
    return box;
}

}  // namespace lcts
