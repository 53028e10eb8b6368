// The packet kernel against the scalar segment tests, lane by lane, on
// adversarial segments: through vertices and edge points, along edges, in the
// primitive's plane, grazing it, ending or starting on it, and random.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "lcts/geometry/segment_packet.h"

namespace lcts {
namespace {

struct Case {
    const char* name;
    std::uint32_t prim;
    std::vector<Vec3> corners;  // the primitive's outline
};

// Segments aimed at the features of a planar primitive with corners `c`.
std::vector<Ray> adversarial_segments(const std::vector<Vec3>& c, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), w(0.0f, 1.0f);
    const Vec3 n = newell_normal(c).cast<float>().normalized();
    Vec3 centre = Vec3::Zero();
    for (const Vec3& v : c) centre += v / static_cast<float>(c.size());
    float size = 0.0f;
    for (const Vec3& v : c) size = std::max(size, (v - centre).norm());
    auto random_point = [&]() -> Vec3 {
        return centre + 1.5f * size * Vec3(u(rng), u(rng), u(rng));
    };
    auto tiny = [&]() -> Vec3 { return 1e-6f * size * Vec3(u(rng), u(rng), u(rng)); };
    std::vector<Ray> out;
    auto through = [&](const Vec3& target, const Vec3& from) {
        // A segment from `from` through `target`, ending on it or beyond it.
        const Vec3 d = target - from;
        out.push_back(Ray{from, d, 0.0f, 1.0f});
        out.push_back(Ray{from, 2.0f * d, 0.0f, 1.0f});
        out.push_back(Ray{target, d, 0.0f, 1.0f});  // starts on it
    };
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec3& a = c[i];
        const Vec3& b = c[(i + 1) % c.size()];
        for (int k = 0; k < 24; ++k) {
            const Vec3 from = random_point() + 2.0f * size * n * (u(rng) > 0 ? 1 : -1);
            through(a, from);                     // a vertex
            through(a + 0.5f * (b - a), from);    // an edge point
            through(a + w(rng) * (b - a), from);  // anywhere on the edge
            through(a + tiny(), from);            // next to a vertex
            // Along the edge, in the plane, and just off it.
            out.push_back(Ray{a - 0.5f * (b - a), 2.0f * (b - a), 0.0f, 1.0f});
            out.push_back(Ray{a + tiny(), (b - a) + tiny(), 0.0f, 1.0f});
            // In the primitive's plane, across it.
            const Vec3 in_plane = centre + size * Vec3(u(rng), u(rng), u(rng));
            const Vec3 p0 = in_plane - n.dot(in_plane - centre) * n;
            out.push_back(Ray{p0, 2.0f * (a - p0), 0.0f, 1.0f});
            // Grazing: nearly parallel to the plane, crossing it near the edge.
            const Vec3 e = a + w(rng) * (b - a);
            const Vec3 along = (b - a).normalized() * size + 1e-4f * size * n;
            out.push_back(Ray{e - along, 2.0f * along, 0.0f, 1.0f});
            out.push_back(Ray{e - along, along, 0.0f, 1.0f});  // ends on the plane
        }
    }
    for (int k = 0; k < 2000; ++k) {
        const Vec3 a = random_point(), b = random_point();
        out.push_back(Ray{a, b - a, 0.0f, 1.0f});
    }
    out.push_back(Ray{centre, Vec3::Zero(), 0.0f, 1.0f});  // zero length, on it
    out.push_back(Ray{centre + n, -n, 0.0f, 1.0f});        // ends exactly on it
    return out;
}

TEST(SegmentPacket, EveryLaneIsTheScalarTest) {
    Geometry g;
    std::vector<Case> cases;
    const std::vector<Vec3> tri{
        {0.1f, 0.2f, 0.3f}, {1.7f, 0.1f, 0.4f}, {0.5f, 1.3f, 0.9f}};
    cases.push_back({"triangle", g.add_triangle(tri[0], tri[1], tri[2]), tri});
    const std::vector<Vec3> axis_quad{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    cases.push_back({"axis-aligned quad", g.add_polygon(axis_quad), axis_quad});
    const std::vector<Vec3> tilted{{0, 0, 0}, {2, 0, 1}, {2, 1.5f, 1}, {0, 1.5f, 0}};
    cases.push_back({"tilted quad", g.add_polygon(tilted), tilted});
    const std::vector<Vec3> concave{{0, 0, 2}, {3, 0, 2}, {3, 1, 2},
                                    {1, 1, 2}, {1, 3, 2}, {0, 3, 2}};
    cases.push_back({"concave hexagon", g.add_polygon(concave), concave});
    const std::vector<Vec3> big{{1e6f, 2e6f, 0}, {3e6f, 2e6f, 1e6f}, {2e6f, 4e6f, 5e5f}};
    cases.push_back({"large triangle", g.add_triangle(big[0], big[1], big[2]), big});
    const std::vector<Vec3> wall{{5, 0, 0}, {5, 0, 4}, {5, 3, 4}, {5, 3, 0}};
    const std::vector<Vec3> wall_normals(4, Vec3::UnitX());
    cases.push_back({"patch", g.add_polygon(wall, wall_normals), wall});
    const std::uint32_t sphere = g.add_sphere({0.5f, 0.5f, 0.5f}, 0.7f);
    cases.push_back({"sphere (scalar path)", sphere, tri});

    std::mt19937 rng(12345);
    std::uniform_int_distribution<std::uint32_t> mask(0, 255);
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const std::vector<Ray> segs = adversarial_segments(c.corners, rng);
        std::size_t hits = 0, misses = 0;
        for (std::size_t first = 0; first < segs.size(); first += SegmentPacket::kWidth) {
            const std::size_t n =
                std::min<std::size_t>(SegmentPacket::kWidth, segs.size() - first);
            SegmentPacket packet;
            packet.load(std::span<const Ray>(segs).subspan(first, n));
            std::uint32_t expected = 0;
            float t = 0.0f;
            for (std::size_t i = 0; i < n; ++i)
                if (g.intersect(c.prim, segs[first + i], t)) expected |= 1u << i;
            hits += static_cast<std::size_t>(__builtin_popcount(expected));
            misses += n - static_cast<std::size_t>(__builtin_popcount(expected));
            // All lanes, then a random subset of them (dropped-out lanes).
            for (const std::uint32_t active :
                 {packet.lanes(), mask(rng) & packet.lanes()}) {
                ASSERT_EQ(packet_hits(g, c.prim, packet, active), expected & active)
                    << "segments " << first << ".." << first + n - 1 << ", active "
                    << active;
                ASSERT_EQ(packet_hits_scalar(g, c.prim, packet, active),
                          expected & active)
                    << "scalar fallback, segments " << first;
            }
        }
        EXPECT_GT(hits, 100u);
        EXPECT_GT(misses, 100u);
    }
    std::printf("packet kernel: %s\n",
                packet_kernel_uses_simd() ? "AVX2 lanes" : "scalar fallback");
}

}  // namespace
}  // namespace lcts
