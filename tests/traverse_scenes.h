#pragma once
// Random and degenerate test scenes and rays for the kd-tree and traversal
// tests, plus the cross-check of every traversal against brute force.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/traverse/traverse.h"

namespace lcts::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// Rays per scene in the cross-checks (fewer under the sanitizers).
inline int ray_budget(int n) {
    return kSanitized ? n / 5 : n;
}

using Rng = std::mt19937;

inline float uniform(Rng& rng, float a, float b) {
    return std::uniform_real_distribution<float>(a, b)(rng);
}
inline Vec3 uniform_vec(Rng& rng, const Vec3& lo, const Vec3& hi) {
    return {uniform(rng, lo.x(), hi.x()), uniform(rng, lo.y(), hi.y()),
            uniform(rng, lo.z(), hi.z())};
}
inline Vec3 random_dir(Rng& rng) {
    std::normal_distribution<float> n;
    Vec3 d(n(rng), n(rng), n(rng));
    return d.squaredNorm() > 0.0f ? Vec3(d.normalized()) : Vec3::UnitX();
}
/// A value on a coarse grid of `steps` cells over [0, size] (shared planes).
inline float grid_value(Rng& rng, int steps, float size) {
    return size * static_cast<float>(std::uniform_int_distribution<int>(0, steps)(rng)) /
           static_cast<float>(steps);
}

inline void add_quad(Geometry& g, const Vec3& a, const Vec3& b, const Vec3& c,
                     const Vec3& d) {
    const Vec3 v[4] = {a, b, c, d};
    g.add_polygon(v);
}

/// Axis-aligned rectangle in plane axis = value, spanning [u0,u1]×[v0,v1].
inline void add_axis_quad(Geometry& g, int axis, float value, float u0, float u1,
                          float v0, float v1) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    auto p = [&](float a, float b) {
        Vec3 q;
        q[axis] = value;
        q[u] = a;
        q[w] = b;
        return q;
    };
    add_quad(g, p(u0, v0), p(u1, v0), p(u1, v1), p(u0, v1));
}

/// Random soup in [0,10]³: small triangles, convex and concave (star)
/// polygons, spheres and cones.
inline Geometry random_soup(std::uint32_t seed, int n) {
    Rng rng(seed);
    Geometry g;
    const Vec3 lo = Vec3::Zero(), hi = Vec3::Constant(10.0f);
    for (int i = 0; i < n; ++i) {
        const int kind = std::uniform_int_distribution<int>(0, 9)(rng);
        const Vec3 c = uniform_vec(rng, lo, hi);
        const float size = uniform(rng, 0.05f, 1.5f);
        if (kind < 5) {
            g.add_triangle(c, c + size * random_dir(rng), c + size * random_dir(rng));
        } else if (kind < 7) {
            // Star polygon (concave for odd spikes > 0) in a random plane
            const Vec3 nrm = random_dir(rng);
            const Vec3 e1 = nrm.unitOrthogonal(), e2 = nrm.cross(e1);
            const int m = std::uniform_int_distribution<int>(3, 12)(rng);
            const bool star = kind == 6 && m >= 5;
            std::vector<Vec3> v;
            for (int j = 0; j < m; ++j) {
                const float a = 2.0f * 3.14159265f * static_cast<float>(j) / m;
                const float r = size * (star && (j % 2) ? 0.4f : 1.0f);
                v.push_back(c + r * std::cos(a) * e1 + r * std::sin(a) * e2);
            }
            g.add_polygon(v);
        } else if (kind < 9) {
            g.add_sphere(c, 0.5f * size);
        } else {
            g.add_cone(c, 0.3f * size, c + size * random_dir(rng),
                       uniform(rng, 0.0f, 0.3f) * size);
        }
    }
    return g;
}

/// Axis-aligned quads on a coarse grid: zero-thickness boxes sharing planes.
inline Geometry axis_quads(std::uint32_t seed, int n) {
    Rng rng(seed);
    Geometry g;
    for (int i = 0; i < n; ++i) {
        const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
        float u0 = grid_value(rng, 8, 8.0f), u1 = grid_value(rng, 8, 8.0f);
        float v0 = grid_value(rng, 8, 8.0f), v1 = grid_value(rng, 8, 8.0f);
        if (u0 == u1) u1 = u0 + 1.0f;
        if (v0 == v1) v1 = v0 + 1.0f;
        add_axis_quad(g, axis, grid_value(rng, 8, 8.0f), std::min(u0, u1),
                      std::max(u0, u1), std::min(v0, v1), std::max(v0, v1));
    }
    return g;
}

/// Many touching unit quads tiling the plane z = 2 (a checkerboard of 12×12,
/// some split into two triangles), plus a few random quads above and below.
inline Geometry coplanar_quads(std::uint32_t seed) {
    Rng rng(seed);
    Geometry g;
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j) {
            const float x = static_cast<float>(i), y = static_cast<float>(j);
            if ((i + j) % 3 == 0) {
                g.add_triangle({x, y, 2}, {x + 1, y, 2}, {x + 1, y + 1, 2});
                g.add_triangle({x, y, 2}, {x + 1, y + 1, 2}, {x, y + 1, 2});
            } else {
                add_axis_quad(g, 2, 2.0f, x, x + 1, y, y + 1);
            }
        }
    for (int i = 0; i < 40; ++i)
        add_axis_quad(g, 2, grid_value(rng, 8, 4.0f), grid_value(rng, 6, 6.0f),
                      6.0f + grid_value(rng, 6, 6.0f), grid_value(rng, 6, 6.0f),
                      6.0f + grid_value(rng, 6, 6.0f));
    return g;
}

/// A grid of touching unit cubes (each face a quad) with some cells missing.
inline Geometry cube_grid(std::uint32_t seed, int n) {
    Rng rng(seed);
    Geometry g;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                if (std::uniform_int_distribution<int>(0, 2)(rng) == 0) continue;
                const Vec3 o(static_cast<float>(i), static_cast<float>(j),
                             static_cast<float>(k));
                for (int axis = 0; axis < 3; ++axis)
                    for (int side = 0; side < 2; ++side) {
                        const int u = (axis + 1) % 3, w = (axis + 2) % 3;
                        add_axis_quad(g, axis, o[axis] + static_cast<float>(side), o[u],
                                      o[u] + 1.0f, o[w], o[w] + 1.0f);
                    }
            }
    return g;
}

/// The four answers of the kd traversals for one ray, against brute force.
/// Returns an empty string when all agree, else a description.
inline std::string check_ray(const KdTree& tree, const Ray& ray,
                             const IgnorePrims& ignore = {}) {
    TraversalCounters c;
    const Geometry& g = tree.geometry();
    const Hit ref = closest_hit_brute(g, ray, c);
    const bool ref_any = any_hit_brute(g, ray, c, ignore);
    const Hit h = closest_hit(tree, ray, c);
    const Hit r = closest_hit_rope(tree, ray, c);
    const bool a = any_hit(tree, ray, c, ignore);
    const bool ar = any_hit_rope(tree, ray, c, ignore);
    auto same = [](const Hit& x, const Hit& y) {
        return x.prim == y.prim && std::memcmp(&x.t, &y.t, sizeof(float)) == 0;
    };
    std::string out;
    char buf[512];
    auto hit_str = [](const Hit& x) {
        char b[64];
        std::snprintf(b, sizeof b, "(prim %u, t %a)", x.prim, static_cast<double>(x.t));
        return std::string(b);
    };
    if (!same(h, ref)) out += " closest_hit " + hit_str(h) + " vs brute " + hit_str(ref);
    if (!same(r, ref))
        out += " closest_hit_rope " + hit_str(r) + " vs brute " + hit_str(ref);
    if (a != ref_any) out += " any_hit " + std::to_string(a);
    if (ar != ref_any) out += " any_hit_rope " + std::to_string(ar);
    if (!out.empty()) {
        std::snprintf(buf, sizeof buf,
                      " ray org (%a, %a, %a) dir (%a, %a, %a) t [%a, %a] ignore %u %u %u %u",
                      ray.org.x(), ray.org.y(), ray.org.z(), ray.dir.x(), ray.dir.y(),
                      ray.dir.z(), static_cast<double>(ray.tmin),
                      static_cast<double>(ray.tmax), ignore.ids()[0], ignore.ids()[1],
                      ignore.ids()[2], ignore.ids()[3]);
        out += buf;
    }
    return out;
}

}  // namespace lcts::test
