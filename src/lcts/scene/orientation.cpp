#include "lcts/scene/orientation.h"

namespace lcts {
namespace {

constexpr std::size_t kMaxLights = 256;

bool planar(const Geometry& g, std::uint32_t prim) {
    const PrimType t = g.type(prim);
    return t == PrimType::Triangle || t == PrimType::Polygon || t == PrimType::Patch;
}

// Unit normal and centroid of a planar primitive (double precision).
void plane_of(const Geometry& g, std::uint32_t prim, Vec3d& normal, Vec3d& centroid) {
    if (g.type(prim) == PrimType::Triangle) {
        const Triangle& t = g.triangle(prim);
        normal = t.e1.cast<double>().cross(t.e2.cast<double>()).normalized();
        centroid = t.v0.cast<double>() + (t.e1 + t.e2).cast<double>() / 3.0;
        return;
    }
    const std::span<const Vec3> v = g.polygon_vertices(prim);
    normal = newell_normal(v).normalized();
    centroid = Vec3d::Zero();
    for (const Vec3& p : v) centroid += p.cast<double>();
    centroid /= static_cast<double>(v.size());
}

}  // namespace

bool is_emitter(const Scene& scene, std::uint32_t prim) {
    return planar(scene.geometry, prim) && scene.material_of(prim).emission.maxCoeff() > 0.0f;
}

std::vector<Vec3d> light_positions(const Scene& scene, std::size_t at_most) {
    const Geometry& g = scene.geometry;
    std::vector<Vec3d> lights;
    for (const PointLight& l : scene.lights) lights.push_back(l.position.cast<double>());
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        if (!is_emitter(scene, p)) continue;
        Vec3d n, c;
        plane_of(g, p, n, c);
        lights.push_back(c);
    }
    if (lights.size() > at_most) {
        std::vector<Vec3d> some;
        for (std::size_t i = 0; i < at_most; ++i)
            some.push_back(lights[i * lights.size() / at_most]);
        lights.swap(some);
    }
    return lights;
}

std::vector<Facing> facing_lights(const Scene& scene) {
    const Geometry& g = scene.geometry;
    // At most kMaxLights of them keep the test linear in the primitives.
    const std::vector<Vec3d> lights = light_positions(scene, kMaxLights);
    const double tol = 1e-6 * static_cast<double>(g.bounds().extent().norm());
    std::vector<Facing> out(g.size(), Facing::Neither);
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        if (!planar(g, p)) continue;
        if (is_emitter(scene, p)) {
            out[p] = Facing::Light;
            continue;
        }
        Vec3d n, c;
        plane_of(g, p, n, c);
        bool front = false, back = false;
        for (const Vec3d& l : lights) {
            const double d = n.dot(l - c);
            front = front || d > tol;
            back = back || d < -tol;
        }
        out[p] = front ? Facing::Towards : back ? Facing::Away : Facing::Neither;
    }
    return out;
}

}  // namespace lcts
