// The visibility oracles against a brute-force loop over the same segments,
// and the shared sample pattern: reproducible, inside both polygons.
#include <gtest/gtest.h>

#include <random>

#include "lcts/kdtree/kdtree.h"
#include "lcts/traverse/traverse.h"
#include "lcts/visibility/oracle.h"

namespace lcts {
namespace {

// Random small occluding triangles between two unit squares 2 apart.
Geometry make_scene(std::uint32_t seed, std::uint32_t& recv, std::uint32_t& src) {
    Geometry g;
    const std::vector<Vec3> a{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<Vec3> b{{0, 0, 2}, {0, 1, 2}, {1, 1, 2}, {1, 0, 2}};
    recv = g.add_polygon(a);
    src = g.add_polygon(b);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int i = 0; i < 40; ++i) {
        const Vec3 c(u(rng), u(rng), 0.2f + 1.6f * u(rng));
        // Returns a Vec3, not an Eigen expression that would refer to a
        // temporary gone at the return.
        auto jitter = [&]() -> Vec3 {
            const float x = u(rng) - 0.5f, y = u(rng) - 0.5f, z = u(rng) - 0.5f;
            return 0.3f * Vec3(x, y, z);
        };
        const Vec3 p0 = c + jitter(), p1 = c + jitter(), p2 = c + jitter();
        g.add_triangle(p0, p1, p2);
    }
    return g;
}

TEST(VisibilityOracle, BackendsMatchBruteForceOnTheSameSegments) {
    for (std::uint32_t seed = 1; seed <= 20; ++seed) {
        std::uint32_t recv = 0, src = 0;
        const Geometry g = make_scene(seed, recv, src);
        const KdTree tree(g, KdBuildParams::standard());
        const auto kd = make_visibility_oracle(VisibilityMethod::Kd, g, &tree);
        const auto em = make_visibility_oracle(VisibilityMethod::Embree, g, &tree);
        const auto rv = g.polygon_vertices(recv);
        const auto sv = g.polygon_vertices(src);
        VisibilityQuery q;
        q.receiver = {rv, recv};
        q.source = {sv, src};
        q.samples = 64;
        q.seed = seed * 7919u;
        std::vector<Ray> segs(64);
        link_segments(q.receiver, q.source, 64, q.seed, segs);
        IgnorePrims ignore;
        ignore.ids = {recv, src};
        int visible = 0;
        TraversalCounters tc;
        for (const Ray& r : segs) visible += any_hit_brute(g, r, tc, ignore) ? 0 : 1;
        OracleCounters c;
        const float vk = kd->query(q, c).visibility;
        const float ve = em->query(q, c).visibility;
        EXPECT_FLOAT_EQ(vk, visible / 64.0f) << "seed " << seed;
        EXPECT_NEAR(ve, visible / 64.0f, 1.5f / 64.0f) << "seed " << seed;
        EXPECT_EQ(c.links, 2u);
        EXPECT_EQ(c.rays, 128u);
    }
}

TEST(VisibilityOracle, SamplePatternIsReproducibleAndInsideThePolygons) {
    const std::vector<Vec3> tri{{0, 0, 0}, {2, 0, 0}, {0, 1, 0}};
    const std::vector<Vec3> hex{{0, 0, 1}, {1, 0, 1}, {1.5f, 1, 1},
                                {1, 2, 1}, {0, 2, 1}, {-0.5f, 1, 1}};
    const LinkPolygon a{tri, 0}, b{hex, 1};
    std::vector<Ray> s1(33), s2(33), s3(33);
    link_segments(a, b, 33, 42, s1);
    link_segments(a, b, 33, 42, s2);
    link_segments(a, b, 33, 43, s3);
    int differ = 0;
    for (int i = 0; i < 33; ++i) {
        EXPECT_EQ(s1[i].org, s2[i].org);
        EXPECT_EQ(s1[i].dir, s2[i].dir);
        differ += s1[i].org != s3[i].org ? 1 : 0;
        const Vec3 p = s1[i].org, q = s1[i].at(1.0f);
        EXPECT_GE(p.x(), -1e-6f);
        EXPECT_GE(p.y(), -1e-6f);
        EXPECT_LE(p.x() / 2 + p.y(), 1.0f + 1e-5f) << "receiver point outside, i=" << i;
        EXPECT_NEAR(q.z(), 1.0f, 1e-5f);
        EXPECT_GE(q.y(), -1e-6f);
        EXPECT_LE(q.y(), 2.0f + 1e-5f);
    }
    EXPECT_GT(differ, 30);
    // Uniform by area over the hexagon: mean of many points near its centroid.
    std::vector<Ray> many(4096);
    link_segments(a, b, 4096, 5, many);
    Vec3 mean = Vec3::Zero();
    for (const Ray& r : many) mean += r.at(1.0f) / 4096.0f;
    EXPECT_NEAR(mean.x(), 0.5f, 0.01f);
    EXPECT_NEAR(mean.y(), 1.0f, 0.01f);
}

}  // namespace
}  // namespace lcts
