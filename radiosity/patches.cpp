#include "radiosity/patches.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <string>

#include "lcts/geometry/footprints.h"
#include "lcts/geometry/polygon.h"
#include "lcts/geometry/twins.h"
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

// A convex loop as patches: kept when a triangle or quad, else a strip of
// quads taken from both ends of the loop (plus a triangle for odd n).
void add_convex(std::vector<InputPatch>& out, const InputPatch& proto,
                std::span<const Vec3> v) {
    const std::size_t n = v.size();
    if (n < 3) return;
    if (n == 3) {
        add_piece(out, proto, {v[0], v[1], v[2]});
        return;
    }
    std::size_t l = 0, r = n - 1;
    while (r - l >= 3) {
        add_piece(out, proto, {v[l], v[l + 1], v[r - 1], v[r]});
        ++l;
        --r;
    }
    if (r - l == 2) add_piece(out, proto, {v[l], v[l + 1], v[r]});
}

}  // namespace

std::vector<InputPatch> make_patches(const lcts::Scene& scene) {
    std::vector<InputPatch> out;
    const lcts::Geometry& g = scene.geometry;
    const double tolerance = lcts::contact_tolerance(g);
    lcts::FootprintFinder finder(g, tolerance);
    const std::vector<std::uint32_t> twins =
        lcts::back_to_back_twins(g, static_cast<float>(tolerance));
    for (std::uint32_t prim = 0; prim < g.size(); ++prim) {
        const lcts::PrimType type = g.type(prim);
        if (type == lcts::PrimType::Sphere || type == lcts::PrimType::Cone) continue;
        check_material(scene, prim);
        InputPatch proto;
        proto.prim = prim;
        proto.twin = twins[prim];
        proto.material = scene.prim_material[prim];
        const lcts::Material& m = scene.materials[proto.material];
        proto.reflectance = m.reflectance;
        proto.emission = m.emission;
        proto.two_sided = m.two_sided;
        // What solids resting on the primitive cover is cut out: no light
        // reaches it and none leaves it.
        for (const std::vector<Vec3d>& p : finder.open_pieces(prim)) {
            std::vector<Vec3> v;
            for (const Vec3d& x : p) v.push_back(x.cast<float>());
            add_convex(out, proto, v);
        }
    }
    return out;
}

}  // namespace radiosity
