#include "radiosity/footprints.h"

#include <cmath>

namespace radiosity {
namespace {

using lcts::Vec3;
using lcts::Vec3d;

// The vertex loop of a triangle or polygon primitive; empty for others.
std::vector<Vec3> loop_of(const lcts::Geometry& g, std::uint32_t prim) {
    switch (g.type(prim)) {
        case lcts::PrimType::Triangle: {
            const lcts::Triangle& t = g.triangle(prim);
            return {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        }
        case lcts::PrimType::Sphere:
        case lcts::PrimType::Cone:
            return {};
        default: {
            const std::span<const Vec3> v = g.polygon_vertices(prim);
            return {v.begin(), v.end()};
        }
    }
}

struct Edge {
    Vec3 a, b;  // the covered side on the left, about the plane's normal
    bool used = false;
};

}  // namespace

std::vector<std::vector<Vec3>> resting_footprints(const lcts::Geometry& g,
                                                  std::uint32_t prim, double tolerance) {
    const std::vector<Vec3> base = loop_of(g, prim);
    std::vector<std::vector<Vec3>> loops;
    if (base.size() < 3) return loops;
    const Vec3d n = lcts::newell_normal(base).normalized();
    const Vec3d origin = base[0].cast<double>();
    auto height = [&](const Vec3& v) { return n.dot(v.cast<double>() - origin); };

    // Bottom edges of the faces standing on the plane.
    std::vector<Edge> edges;
    for (std::uint32_t q = 0; q < g.size(); ++q) {
        if (q == prim) continue;
        const lcts::Aabb box = g.bounds(q);
        // Its bounds must reach the plane and its front.
        const Vec3d lo = box.lo.cast<double>(), hi = box.hi.cast<double>();
        Vec3d low, high;
        for (int k = 0; k < 3; ++k) {
            low[k] = n[k] >= 0.0 ? lo[k] : hi[k];
            high[k] = n[k] >= 0.0 ? hi[k] : lo[k];
        }
        if (n.dot(low - origin) > tolerance || n.dot(high - origin) <= tolerance)
            continue;
        const std::vector<Vec3> v = loop_of(g, q);
        if (v.size() < 3) continue;
        const std::size_t m = v.size();
        bool behind = false, in_front = false;
        for (const Vec3& p : v) {
            const double h = height(p);
            behind |= h < -tolerance;
            in_front |= h > tolerance;
        }
        if (behind || !in_front) continue;
        const Vec3d nq = lcts::newell_normal(v);
        for (std::size_t i = 0; i < m; ++i) {
            const Vec3& a = v[i];
            const Vec3& b = v[(i + 1) % m];
            if (std::abs(height(a)) > tolerance || std::abs(height(b)) > tolerance)
                continue;
            // Left of a→b about n is n × (b − a); the face hides its back.
            const Vec3d left = n.cross((b - a).cast<double>());
            if (left.dot(nq) < 0.0)
                edges.push_back({a, b});
            else
                edges.push_back({b, a});
        }
    }

    // Chain the edges into closed loops, end to start.
    const double tol2 = tolerance * tolerance;
    auto meets = [&](const Vec3& p, const Vec3& q) {
        return (p - q).cast<double>().squaredNorm() <= tol2;
    };
    for (std::size_t s = 0; s < edges.size(); ++s) {
        if (edges[s].used) continue;
        edges[s].used = true;
        std::vector<std::size_t> chain{s};
        bool closed = false;
        while (!closed) {
            const Vec3& end = edges[chain.back()].b;
            if (chain.size() > 2 && meets(end, edges[s].a)) {
                closed = true;
                break;
            }
            std::size_t next = edges.size();
            for (std::size_t k = 0; k < edges.size() && next == edges.size(); ++k)
                if (!edges[k].used && meets(edges[k].a, end)) next = k;
            if (next == edges.size()) break;
            edges[next].used = true;
            chain.push_back(next);
        }
        if (!closed) continue;
        std::vector<Vec3> loop;
        Vec3d twice_area = Vec3d::Zero();
        for (std::size_t k : chain) loop.push_back(edges[k].a);
        for (std::size_t k = 0; k < loop.size(); ++k)
            twice_area += loop[k].cast<double>().cross(
                loop[(k + 1) % loop.size()].cast<double>());
        // Counter-clockwise: covered inside. Clockwise: free space inside.
        if (twice_area.dot(n) > 0.0) loops.push_back(std::move(loop));
    }
    return loops;
}

}  // namespace radiosity
