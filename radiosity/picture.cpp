#include "radiosity/picture.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "lcts/traverse/traverse.h"
#include "radiosity/exposure.h"
#include "radiosity/exr_image.h"
#include "radiosity/patch_locator.h"

namespace radiosity {
namespace {

using lcts::Vec3;

// How far inside the convex polygon (about `normal`) the point lies: the
// smallest signed distance to an edge line (negative outside).
float inside_measure(std::span<const Vec3> poly, const Vec3& normal, const Vec3& x) {
    float m = lcts::kInfinity;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Vec3 e = poly[(i + 1) % poly.size()] - poly[i];
        const float len = e.norm();
        if (len <= 0.0f) continue;
        m = std::min(m, normal.dot(e.cross(x - poly[i])) / len);
    }
    return m;
}

// Barycentric interpolation of three vertex values at x in triangle (a, b, c);
// `quality` receives the smallest barycentric coordinate.
Vec3 interpolate(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& va,
                 const Vec3& vb, const Vec3& vc, const Vec3& x, float& quality) {
    const Vec3 n = (b - a).cross(c - a);
    const float d = n.squaredNorm();
    if (d <= 0.0f) {
        quality = -1.0f;
        return va;
    }
    float wb = n.dot((x - a).cross(c - a)) / d;
    float wc = n.dot((b - a).cross(x - a)) / d;
    float wa = 1.0f - wb - wc;
    quality = std::min({wa, wb, wc});
    wa = std::max(wa, 0.0f);
    wb = std::max(wb, 0.0f);
    wc = std::max(wc, 0.0f);
    const float s = wa + wb + wc;
    return (wa * va + wb * vb + wc * vc) / s;
}

}  // namespace

lcts::Image render_radiosity(const lcts::Scene& scene, const Solution& sol,
                             const LeafMesh& mesh, const lcts::KdTree& tree,
                             int resolution) {
    lcts::Camera cam;
    if (scene.camera) {
        cam = *scene.camera;
    } else {
        const lcts::Aabb box = scene.geometry.bounds();
        const Vec3 c = box.center();
        const float diag = box.extent().norm();
        cam.at = c;
        cam.from = c - Vec3(0, 0, 1.6f * diag);
        cam.angle = 40.0f;
    }
    const int res = resolution > 0 ? resolution : cam.resolution;
    const PatchLocator locator(sol.patches, scene.geometry.size());

    // The patch of `candidates` the point x lies deepest inside, of those
    // facing the ray when there are any (the two sides of a two-sided
    // surface); `inside` receives how deep.
    auto deepest = [&](std::span<const std::uint32_t> candidates, const Vec3& x,
                       const Vec3& dir, float& inside) {
        std::uint32_t best = candidates[0];
        float best_in = -lcts::kInfinity;
        bool best_faces = false;
        for (std::uint32_t p : candidates) {
            const InputPatch& ip = sol.patches[p];
            const float in = inside_measure(std::span<const Vec3>(ip.v.data(), ip.count),
                                            ip.normal, x);
            const bool faces = ip.normal.dot(dir) < 0.0f;
            if ((faces && !best_faces) || (faces == best_faces && in > best_in)) {
                best_in = in;
                best = p;
                best_faces = faces;
            }
        }
        inside = best_in;
        return best;
    };

    // Radiosity seen through sub-pixel (sx, sy) of a 2res × 2res grid.
    auto shade = [&](int sx, int sy) -> Vec3 {
        const lcts::Ray ray = cam.primary_ray(sx, sy, 2 * res);
        lcts::TraversalCounters tc;
        const lcts::Hit hit = lcts::closest_hit(tree, ray, tc);
        if (!hit.valid()) return scene.background;
        const Vec3 x = ray.at(hit.t);
        const std::span<const std::uint32_t> all = locator.patches_of(hit.prim);
        if (all.empty()) return Vec3::Constant(0.02f);
        // The patches near x hold every patch that contains it; only when
        // none does is the deepest one sought among all.
        const std::span<const std::uint32_t> near = locator.near(hit.prim, x);
        float inside = -lcts::kInfinity;
        std::uint32_t best = near.empty() ? all[0] : deepest(near, x, ray.dir, inside);
        if (!(inside >= 0.0f) && near.size() < all.size())
            best = deepest(all, x, ray.dir, inside);
        const Vec3& n = sol.patches[best].normal;
        std::uint32_t id = best;
        while (!sol.elements[id].leaf()) {
            const auto c0 = static_cast<std::uint32_t>(sol.elements[id].first_child);
            std::uint32_t pick = c0;
            float pick_in = -lcts::kInfinity;
            for (std::uint32_t c = c0; c < c0 + 4; ++c) {
                const float in = inside_measure(sol.elements[c].corners(), n, x);
                if (in > pick_in) {
                    pick_in = in;
                    pick = c;
                }
            }
            id = pick;
        }
        const Element& e = sol.elements[id];
        const auto& cell = mesh.cells[static_cast<std::size_t>(mesh.cell_of_element[id])];
        const auto& pr = mesh.point_radiosity;
        float q0 = 0.0f, q1 = -1.0f;
        Vec3 b = interpolate(e.v[0], e.v[1], e.v[2], pr[cell[0]], pr[cell[1]],
                             pr[cell[2]], x, q0);
        if (e.count == 4) {
            const Vec3 b1 = interpolate(e.v[0], e.v[2], e.v[3], pr[cell[0]], pr[cell[2]],
                                        pr[cell[3]], x, q1);
            if (q1 > q0) b = b1;
        }
        return b;
    };

    lcts::Image img(res, res);
    tbb::parallel_for(0, res, [&](int y) {
        for (int x = 0; x < res; ++x) {
            Vec3 sum = Vec3::Zero();
            for (int k = 0; k < 4; ++k) sum += shade(2 * x + (k & 1), 2 * y + (k >> 1));
            img.at(x, y) = 0.25f * sum;
        }
    });
    return img;
}

lcts::Image render_solution(const lcts::Scene& scene, const Solution& sol,
                            const LeafMesh& mesh, const lcts::KdTree& tree,
                            int resolution) {
    lcts::Image img = render_radiosity(scene, sol, mesh, tree, resolution);
    const auto scale = static_cast<float>(solution_exposure(sol, mesh));
    for (Vec3& p : img.pixels) p *= scale;
    return img;
}

std::string picture_file(const std::filesystem::path& path, const lcts::Scene& scene,
                         const Solution& sol, const LeafMesh& mesh,
                         const lcts::KdTree& tree, int resolution) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".exr")
        return lcts::encode_png(render_solution(scene, sol, mesh, tree, resolution));
    lcts::Image img = render_radiosity(scene, sol, mesh, tree, resolution);
    for (Vec3& p : img.pixels) p *= static_cast<float>(1.0 / std::numbers::pi);
    return encode_exr(img);
}

double solution_exposure(const Solution& sol, const LeafMesh& mesh) {
    std::vector<std::pair<double, double>> lum_area;
    for (int pass = 0; pass < 2 && lum_area.empty(); ++pass) {
        for (std::uint32_t id : mesh.leaves) {
            const Element& e = sol.elements[id];
            if (pass == 0 && sol.patches[e.patch].emission.maxCoeff() > 0.0f) continue;
            const double l = luminance(e.radiosity.x(), e.radiosity.y(), e.radiosity.z());
            if (std::isfinite(l)) lum_area.emplace_back(l, e.area);
        }
    }
    return auto_exposure(std::move(lum_area));
}

}  // namespace radiosity
