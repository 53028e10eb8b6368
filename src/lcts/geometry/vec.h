#pragma once
// Basic geometric types: vectors, segment rays and axis-aligned boxes.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>

namespace lcts {

using Vec3 = Eigen::Vector3f;
using Vec3d = Eigen::Vector3d;
using Vec2 = Eigen::Vector2f;

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

/// A segment ray: points org + t·dir for t in [tmin, tmax]. `dir` need not be
/// unit length; t is measured in units of |dir|.
struct Ray {
    Vec3 org = Vec3::Zero();
    Vec3 dir = Vec3::UnitZ();
    float tmin = 0.0f;
    float tmax = kInfinity;

    Vec3 at(float t) const { return org + t * dir; }
};

/// Axis-aligned box [lo, hi]. The default box is empty (lo > hi).
struct Aabb {
    Vec3 lo = Vec3::Constant(kInfinity);
    Vec3 hi = Vec3::Constant(-kInfinity);

    bool empty() const { return (lo.array() > hi.array()).any(); }
    void extend(const Vec3& p) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    void extend(const Aabb& b) {
        lo = lo.cwiseMin(b.lo);
        hi = hi.cwiseMax(b.hi);
    }
    Vec3 extent() const { return hi - lo; }
    Vec3 center() const { return 0.5f * (lo + hi); }
    /// Surface area; 0 for an empty or flat-in-two-axes box.
    float area() const {
        if (empty()) return 0.0f;
        const Vec3 e = extent();
        return 2.0f * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
    }
    /// Closed-interval containment test.
    bool contains(const Vec3& p) const {
        return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    }
    /// The common part of two boxes (empty when they do not touch).
    Aabb intersection(const Aabb& b) const {
        return {lo.cwiseMax(b.lo), hi.cwiseMin(b.hi)};
    }
    bool finite() const { return lo.allFinite() && hi.allFinite(); }
    /// The distinct corners of a non-empty box, x fastest: 8, or 4, 2 or 1
    /// when it is flat along one, two or three axes.
    struct Corners {
        std::array<Vec3, 8> points;
        std::size_t count = 0;
        std::span<const Vec3> view() const { return {points.data(), count}; }
    };
    Corners corners() const {
        Corners out;
        for (int k = 0; k < 8; ++k) {
            if (((k & 1) && lo.x() == hi.x()) || ((k & 2) && lo.y() == hi.y()) ||
                ((k & 4) && lo.z() == hi.z()))
                continue;
            out.points[out.count++] =
                Vec3((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                     (k & 4) ? hi.z() : lo.z());
        }
        return out;
    }
};

/// The parametric interval where `ray` is inside the closed box `box`, clipped to
/// [ray.tmin, ray.tmax]. Returns false when the ray misses the box.
inline bool clip_ray(const Aabb& box, const Ray& ray, float& t0, float& t1) {
    t0 = ray.tmin;
    t1 = ray.tmax;
    for (int k = 0; k < 3; ++k) {
        const float inv = 1.0f / ray.dir[k];
        float tn = (box.lo[k] - ray.org[k]) * inv;
        float tf = (box.hi[k] - ray.org[k]) * inv;
        if (std::isnan(tn) || std::isnan(tf)) {
            // Parallel to the slab and exactly on its boundary plane: inside.
            if (ray.org[k] < box.lo[k] || ray.org[k] > box.hi[k]) return false;
            continue;
        }
        if (tn > tf) std::swap(tn, tf);
        t0 = std::max(t0, tn);
        t1 = std::min(t1, tf);
    }
    return t0 <= t1;
}

}  // namespace lcts
