#include "radiosity/orientation_warnings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lcts/scene/orientation.h"
#include "lcts/traverse/traverse.h"

namespace radiosity {

bool lights_enclosed(const lcts::Scene& scene, const lcts::KdTree& tree) {
    const std::vector<lcts::Vec3d> lights = lcts::light_positions(scene, 64);
    if (lights.empty()) return false;
    const lcts::Aabb box = scene.geometry.bounds();
    const float near = 1e-6f * (box.hi - box.lo).norm();
    // Directions on a Fibonacci sphere, about 1000 rays in all.
    const int rays = std::max(16, 1000 / static_cast<int>(lights.size()));
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    lcts::TraversalCounters tc;
    for (const lcts::Vec3d& light : lights) {
        for (int i = 0; i < rays; ++i) {
            const double z = 1.0 - (2.0 * i + 1.0) / rays;
            const double r = std::sqrt(1.0 - z * z);
            const double phi = golden * i;
            lcts::Ray ray;
            ray.org = light.cast<float>();
            ray.dir =
                lcts::Vec3(static_cast<float>(r * std::cos(phi)),
                           static_cast<float>(r * std::sin(phi)), static_cast<float>(z));
            ray.tmin = near;  // past the light's own surface
            if (!lcts::closest_hit(tree, ray, tc).valid()) return false;
        }
    }
    return true;
}

std::vector<std::string> orientation_warnings(const lcts::Scene& scene,
                                              const Solution& sol,
                                              const lcts::KdTree& tree) {
    std::vector<std::string> out;
    char line[400];
    const SolveStats& st = sol.stats;
    if (st.emitted > 0.0 && st.escaped > 0.5 * st.emitted &&
        lights_enclosed(scene, tree)) {
        std::snprintf(
            line, sizeof line,
            "%.0f%% of the emitted power escapes although surfaces enclose the lights: "
            "surfaces may face outwards (the front is the counter-clockwise "
            "side); try --two-sided",
            100.0 * st.escaped / st.emitted);
        out.emplace_back(line);
    }

    // Irradiance received and area per primitive, over its patches' leaves
    // (both sides of a two-sided one).
    const std::uint32_t prims = scene.primitive_count();
    std::vector<double> received(prims, 0.0), patch_area(prims, 0.0);
    for (const Element& e : sol.elements)
        if (e.leaf())
            received[sol.patches[e.patch].prim] +=
                static_cast<double>(e.irradiance.maxCoeff()) * e.area;
    for (const InputPatch& ip : sol.patches) patch_area[ip.prim] += ip.area;
    const std::vector<lcts::Facing> facing = lcts::facing_lights(scene);
    std::vector<double> dark_area(prims, 0.0);
    for (std::uint32_t p = 0; p < prims; ++p)
        if (received[p] == 0.0 && facing[p] == lcts::Facing::Away)
            dark_area[p] = patch_area[p];
    int surfaces = 0;
    double area = 0.0;
    for (double a : dark_area)
        if (a > 0.0) {
            ++surfaces;
            area += a;
        }
    if (area >= 0.01 * sol.total_area) {
        std::snprintf(line, sizeof line,
                      "%d surface%s (%.0f%% of the area) receive%s nothing and face away "
                      "from every light: are their normals reversed? (the front is the "
                      "counter-clockwise side; try --two-sided)",
                      surfaces, surfaces == 1 ? "" : "s", 100.0 * area / sol.total_area,
                      surfaces == 1 ? "s" : "");
        out.emplace_back(line);
    }
    return out;
}

}  // namespace radiosity
