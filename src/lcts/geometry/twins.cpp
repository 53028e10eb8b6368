#include "lcts/geometry/twins.h"

#include "lcts/geometry/polygon.h"

#include <algorithm>

namespace lcts {
namespace {

// The plane's normal (not a patch's shading normals).
Vec3 plane_normal(const Geometry& g, std::uint32_t prim) {
    if (g.type(prim) == PrimType::Triangle) {
        const Triangle& t = g.triangle(prim);
        return t.e1.cross(t.e2).normalized();
    }
    return g.polygon(prim).normal;
}

// Every vertex of `a` lies within `tolerance` of a vertex of `b` (and the
// counts agree).
bool same_place(const std::vector<Vec3>& a, const std::vector<Vec3>& b, float tolerance) {
    if (a.size() != b.size()) return false;
    const float squared = tolerance * tolerance;
    return std::all_of(a.begin(), a.end(), [&](const Vec3& p) {
        return std::any_of(b.begin(), b.end(),
                           [&](const Vec3& q) { return (p - q).squaredNorm() <= squared; });
    });
}

}  // namespace

std::vector<std::uint32_t> back_to_back_twins(const Geometry& g, float tolerance) {
    std::vector<std::uint32_t> twin(g.size(), kNoPrimitive);
    // Sweep the planar primitives in the order of their bounds' lower x: a twin
    // starts within the tolerance.
    std::vector<std::uint32_t> order;
    for (std::uint32_t p = 0; p < g.size(); ++p)
        if (g.type(p) != PrimType::Sphere && g.type(p) != PrimType::Cone) order.push_back(p);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        const float xa = g.bounds(a).lo.x(), xb = g.bounds(b).lo.x();
        return xa != xb ? xa < xb : a < b;
    });
    for (std::size_t i = 0; i < order.size(); ++i) {
        const std::uint32_t a = order[i];
        const Aabb box_a = g.bounds(a);
        const std::vector<Vec3> va = vertex_loop(g, a);
        const Vec3 na = plane_normal(g, a);
        for (std::size_t j = i + 1; j < order.size(); ++j) {
            const std::uint32_t b = order[j];
            const Aabb box_b = g.bounds(b);
            if (box_b.lo.x() > box_a.lo.x() + tolerance) break;
            if (((box_a.lo - box_b.lo).cwiseAbs().array() > tolerance).any() ||
                ((box_a.hi - box_b.hi).cwiseAbs().array() > tolerance).any())
                continue;
            if (na.dot(plane_normal(g, b)) >= -0.999f ||
                !same_place(va, vertex_loop(g, b), tolerance))
                continue;
            if (twin[a] == kNoPrimitive || b < twin[a]) twin[a] = b;
            if (twin[b] == kNoPrimitive || a < twin[b]) twin[b] = a;
        }
    }
    return twin;
}

}  // namespace lcts
