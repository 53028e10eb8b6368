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
        std::vector<double> weight(64);
        link_segments(q.receiver, q.source, 64, q.seed, segs);
        segment_weights(q.receiver, q.source, segs, weight);
        const IgnorePrims ignore(recv, src);
        std::vector<std::uint8_t> blocked(64);
        TraversalCounters tc;
        for (int i = 0; i < 64; ++i) blocked[i] = any_hit_brute(g, segs[i], tc, ignore);
        const float expected = weighted_visibility(weight, blocked);
        // Embree's watertight test may decide a segment grazing an edge the
        // other way: allow the heaviest segment's share.
        double total = 0.0, heaviest = 0.0;
        for (double w : weight) {
            total += w;
            heaviest = std::max(heaviest, w);
        }
        const double one_segment = total > 0.0 ? heaviest / total : 1.0 / 64.0;
        OracleCounters c;
        const float vk = kd->query(q, c).visibility;
        const float ve = em->query(q, c).visibility;
        EXPECT_EQ(vk, expected) << "seed " << seed;
        EXPECT_NEAR(ve, expected, 1.01 * one_segment + 1e-6) << "seed " << seed;
        EXPECT_EQ(c.links, 2u);
        EXPECT_EQ(c.rays, 128u);
    }
}

TEST(VisibilityOracle, SegmentsWeighTheirFormFactorKernel) {
    // Receiver: unit square in z = 0 facing +z. Source: unit square in z = 1
    // facing −z; a second source in z = 1 facing +z (away from the receiver).
    const std::vector<Vec3> recv{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<Vec3> down{{0, 0, 1}, {0, 1, 1}, {1, 1, 1}, {1, 0, 1}};
    const std::vector<Vec3> up{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const LinkPolygon r{recv, 0}, s{down, 1}, away{up, 2};
    const std::vector<Ray> segs{Ray{{0.5f, 0.5f, 0}, {0, 0, 1}, 0, 1},
                                Ray{{0, 0.5f, 0}, {1, 0, 1}, 0, 1}};
    std::vector<double> w(2);
    segment_weights(r, s, segs, w);
    EXPECT_DOUBLE_EQ(w[0], 1.0);   // cos 0 · cos 0 / 1²
    EXPECT_DOUBLE_EQ(w[1], 0.25);  // cos 45° · cos 45° / (√2)²
    segment_weights(r, away, segs, w);
    EXPECT_EQ(w[0], 0.0);
    EXPECT_EQ(w[1], 0.0);
    // Weighted: the blocked heavy segment dominates; no weight: plain fraction.
    const std::vector<double> some{3.0, 1.0}, none{0.0, 0.0};
    const std::vector<std::uint8_t> first_blocked{1, 0};
    EXPECT_FLOAT_EQ(weighted_visibility(some, first_blocked), 0.25f);
    EXPECT_FLOAT_EQ(weighted_visibility(none, first_blocked), 0.5f);
}

// A link from a block's side face to the floor it stands on: floor points
// under the block lie behind the face, so the segments to them are blocked by
// the block but carry none of the form factor. Every segment to the floor in
// front of the face is free, so the visibility is exactly 1 for every backend
// (an area-weighted count would give about the share of the floor in front).
TEST(VisibilityOracle, SamplesBehindTheReceiverDoNotCountAsBlocked) {
    Geometry g;
    const std::vector<Vec3> floor{{-2, 0, -2}, {-2, 0, 2}, {2, 0, 2}, {2, 0, -2}};
    const std::uint32_t floor_id = g.add_polygon(floor);
    // Unit cube [0,1]³ on the floor; its +x face is the receiver.
    const std::vector<Vec3> face{{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}};
    const std::uint32_t face_id = g.add_polygon(face);
    const std::vector<std::vector<Vec3>> others{
        {{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}},   // −x
        {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},   // +y (top)
        {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}},   // −z
        {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};  // +z
    for (const auto& q : others) g.add_polygon(q);
    const KdTree tree(g, KdBuildParams::standard());
    // The floor under and behind the block: x in [-2, 1], beside it x in [1, 2].
    const std::vector<Vec3> strip{{-2, 0, 0}, {-2, 0, 1}, {2, 0, 1}, {2, 0, 0}};
    VisibilityQuery q;
    q.receiver = {face, face_id};
    q.source = {strip, floor_id};
    q.samples = 64;
    q.seed = 11;
    std::vector<Ray> segs(64);
    link_segments(q.receiver, q.source, 64, q.seed, segs);
    // The case the weights are for: many segments end behind the face and
    // some of those pass through the block's far side.
    const IgnorePrims ignore(face_id, floor_id);
    TraversalCounters tc;
    int behind = 0, blocked = 0;
    for (const Ray& ray : segs) {
        behind += ray.at(1.0f).x() < 1.0f ? 1 : 0;
        blocked += any_hit_brute(g, ray, tc, ignore) ? 1 : 0;
    }
    ASSERT_GT(behind, 16);
    ASSERT_GT(blocked, 8);
    for (VisibilityMethod m :
         {VisibilityMethod::Kd, VisibilityMethod::Embree, VisibilityMethod::Rope,
          VisibilityMethod::Shaft, VisibilityMethod::Hlcts}) {
        const auto oracle = make_visibility_oracle(m, g, &tree);
        OracleCounters c;
        EXPECT_EQ(oracle->query(q, c).visibility, 1.0f) << method_name(m);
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

// The segments of a link scaled by 1e10 are the scaled segments (to float
// rounding) and weigh alike: no fan area or kernel weight overflows.
TEST(VisibilityOracle, SamplePatternIsScaleSafe) {
    const std::vector<Vec3> quad{{0, 0, 0}, {3, 0, 0}, {2.5f, 1, 0}, {0.5f, 2, 0}};
    const std::vector<Vec3> top{{0, 0, 1}, {0, 2, 1}, {3, 2, 1}, {3, 0, 1}};
    std::vector<Vec3> big_quad, big_top;
    for (const Vec3& v : quad) big_quad.push_back(1e10f * v);
    for (const Vec3& v : top) big_top.push_back(1e10f * v);
    const LinkPolygon a{quad, 0}, b{top, 1}, big_a{big_quad, 0}, big_b{big_top, 1};
    std::vector<Ray> s1(64), s2(64);
    std::vector<double> w1(64), w2(64);
    link_segments(a, b, 64, 9, s1);
    link_segments(big_a, big_b, 64, 9, s2);
    segment_weights(a, b, s1, w1);
    segment_weights(big_a, big_b, s2, w2);
    std::vector<std::uint8_t> blocked(64, 0);
    for (int i = 0; i < 64; i += 3) blocked[i] = 1;
    for (int i = 0; i < 64; ++i) {
        ASSERT_TRUE(s2[i].org.allFinite() && s2[i].dir.allFinite()) << i;
        EXPECT_NEAR(s2[i].org.x() / 1e10f, s1[i].org.x(), 1e-5f) << i;
        EXPECT_NEAR(s2[i].org.y() / 1e10f, s1[i].org.y(), 1e-5f) << i;
        EXPECT_NEAR(s2[i].at(1.0f).x() / 1e10f, s1[i].at(1.0f).x(), 1e-5f) << i;
        ASSERT_TRUE(std::isfinite(w2[i]) && w2[i] > 0.0) << i;
    }
    EXPECT_NEAR(weighted_visibility(w1, blocked), weighted_visibility(w2, blocked), 1e-5);
}

}  // namespace
}  // namespace lcts
