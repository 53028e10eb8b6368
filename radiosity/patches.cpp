#include "radiosity/patches.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "lcts/geometry/polygon.h"
#include "lcts/scene/error.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using lcts::Vec3d;

std::string rgb(const Vec3& c) {
    return "(" + std::to_string(c.x()) + ", " + std::to_string(c.y()) + ", " +
           std::to_string(c.z()) + ")";
}

void check_material(const lcts::Scene& scene, std::uint32_t prim) {
    const lcts::Material& m = scene.material_of(prim);
    const int line =
        prim < scene.prim_line.size() ? static_cast<int>(scene.prim_line[prim]) : 0;
    for (int c = 0; c < 3; ++c) {
        const float r = m.reflectance[c];
        if (!(r >= 0.0f && r < 1.0f))
            throw lcts::InputError(scene.source_of(prim), line,
                                   "material '" + m.name + "': reflectance " +
                                       rgb(m.reflectance) + " is outside [0, 1)");
        const float e = m.emission[c];
        if (!(e >= 0.0f && std::isfinite(e)))
            throw lcts::InputError(scene.source_of(prim), line,
                                   "material '" + m.name + "': emission " +
                                       rgb(m.emission) +
                                       " must be finite and non-negative");
    }
}

void add_piece(std::vector<InputPatch>& out, const InputPatch& proto,
               std::initializer_list<Vec3> verts) {
    InputPatch p = proto;
    p.count = static_cast<int>(verts.size());
    int i = 0;
    for (const Vec3& v : verts) p.v[static_cast<std::size_t>(i++)] = v;
    const Vec3d n = lcts::newell_normal(std::span<const Vec3>(p.v.data(), p.count));
    const double len = n.norm();
    if (!(len > 0.0)) return;
    p.area = 0.5 * len;
    p.normal = (n / len).cast<float>();
    out.push_back(p);
    if (!proto.two_sided) return;
    // The back side: the same piece, vertex order and normal reversed.
    std::reverse(p.v.begin(), p.v.begin() + p.count);
    p.normal = -p.normal;
    out.push_back(p);
}

}  // namespace

std::vector<InputPatch> make_patches(const lcts::Scene& scene) {
    std::vector<InputPatch> out;
    const lcts::Geometry& g = scene.geometry;
    for (std::uint32_t prim = 0; prim < g.size(); ++prim) {
        const lcts::PrimType type = g.type(prim);
        if (type == lcts::PrimType::Sphere || type == lcts::PrimType::Cone) continue;
        check_material(scene, prim);
        InputPatch proto;
        proto.prim = prim;
        proto.material = scene.prim_material[prim];
        const lcts::Material& m = scene.materials[proto.material];
        proto.reflectance = m.reflectance;
        proto.emission = m.emission;
        proto.two_sided = m.two_sided;
        if (type == lcts::PrimType::Triangle) {
            const lcts::Triangle& t = g.triangle(prim);
            add_piece(out, proto, {t.v0, t.v0 + t.e1, t.v0 + t.e2});
            continue;
        }
        const std::span<const Vec3> v = g.polygon_vertices(prim);
        const std::size_t n = v.size();
        const Vec3d normal = lcts::newell_normal(v);
        if (n == 3) {
            add_piece(out, proto, {v[0], v[1], v[2]});
        } else if (lcts::is_convex_polygon(v, normal, 1e-9)) {
            // Strip of quads taken from both ends of the loop (convex pieces).
            std::size_t l = 0, r = n - 1;
            while (r - l >= 3) {
                add_piece(out, proto, {v[l], v[l + 1], v[r - 1], v[r]});
                ++l;
                --r;
            }
            if (r - l == 2) add_piece(out, proto, {v[l], v[l + 1], v[r]});
        } else {
            const lcts::Polygon& poly = g.polygon(prim);
            for (const auto& t : lcts::triangulate_polygon(v, poly.axis_u, poly.axis_v))
                add_piece(out, proto, {v[t[0]], v[t[1]], v[t[2]]});
        }
    }
    return out;
}

}  // namespace radiosity
