// Primitive intersection routines against closed-form answers.
#include <gtest/gtest.h>

#include <array>
#include <random>

#include "lcts/geometry/primitives.h"
#include "lcts/geometry/twins.h"

namespace lcts {
namespace {

TEST(Geometry, TriangleHitAndMiss) {
    Geometry g;
    const std::uint32_t id = g.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    float t = 0;
    EXPECT_TRUE(g.intersect(id, Ray{{0.25f, 0.25f, -1}, {0, 0, 1}, 0, 10}, t));
    EXPECT_FLOAT_EQ(t, 1.0f);
    EXPECT_FALSE(g.intersect(id, Ray{{0.75f, 0.75f, -1}, {0, 0, 1}, 0, 10}, t));
    EXPECT_FALSE(g.intersect(id, Ray{{0.25f, 0.25f, -1}, {0, 0, 1}, 0, 0.5f}, t));
}

TEST(Geometry, ConcavePolygonRejectsNotch) {
    // An L shape: the notch at (1.5, 1.5) is outside.
    const std::array<Vec3, 6> l{Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0),
                                Vec3(1, 1, 0), Vec3(1, 2, 0), Vec3(0, 2, 0)};
    Geometry g;
    const std::uint32_t id = g.add_polygon(l);
    float t = 0;
    EXPECT_TRUE(g.intersect(id, Ray{{0.5f, 1.5f, 1}, {0, 0, -1}, 0, 10}, t));
    EXPECT_FALSE(g.intersect(id, Ray{{1.5f, 1.5f, 1}, {0, 0, -1}, 0, 10}, t));
    EXPECT_TRUE(g.intersect(id, Ray{{1.5f, 0.5f, 1}, {0, 0, -1}, 0, 10}, t));
}

TEST(Geometry, SphereFromOutsideAndInside) {
    Geometry g;
    const std::uint32_t id = g.add_sphere({0, 0, 5}, 1);
    float t = 0;
    ASSERT_TRUE(g.intersect(id, Ray{{0, 0, 0}, {0, 0, 1}, 0, kInfinity}, t));
    EXPECT_FLOAT_EQ(t, 4.0f);
    ASSERT_TRUE(g.intersect(id, Ray{{0, 0, 5}, {0, 0, 1}, 0, kInfinity}, t));
    EXPECT_FLOAT_EQ(t, 1.0f);
}

TEST(Geometry, OpenConeAndCylinder) {
    Geometry g;
    const std::uint32_t cyl = g.add_cone({0, 0, 0}, 1, {0, 0, 2}, 1);
    const std::uint32_t cone = g.add_cone({0, 0, 0}, 1, {0, 0, 2}, 0);
    float t = 0;
    ASSERT_TRUE(g.intersect(cyl, Ray{{-3, 0, 1}, {1, 0, 0}, 0, kInfinity}, t));
    EXPECT_FLOAT_EQ(t, 2.0f);
    // No caps: a ray along the axis misses the cylinder.
    EXPECT_FALSE(g.intersect(cyl, Ray{{0, 0, -1}, {0, 0, 1}, 0, kInfinity}, t));
    // Halfway up the cone the radius is 0.5.
    ASSERT_TRUE(g.intersect(cone, Ray{{-3, 0, 1}, {1, 0, 0}, 0, kInfinity}, t));
    EXPECT_NEAR(t, 2.5f, 1e-6f);
    // Above the apex height: miss (and the other nappe is excluded).
    EXPECT_FALSE(g.intersect(cone, Ray{{-3, 0, 3}, {1, 0, 0}, 0, kInfinity}, t));
}

TEST(Geometry, ClippedBoundsAreConservative) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 1000; ++i) {
        Geometry g;
        const std::uint32_t id = g.add_triangle(
            {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)});
        Aabb box{Vec3(u(rng), u(rng), u(rng)), Vec3::Zero()};
        box.hi = box.lo + Vec3::Constant(0.7f);
        const Aabb clipped = g.clipped_bounds(id, box);
        // Every sampled point of the triangle inside the box is in the clipped box.
        const Triangle& tri = g.triangle(id);
        for (int s = 0; s < 200; ++s) {
            float a = std::abs(u(rng)), b = std::abs(u(rng));
            if (a + b > 1) {
                a = 1 - a;
                b = 1 - b;
            }
            const Vec3 p = tri.v0 + a * tri.e1 + b * tri.e2;
            if (box.contains(p)) {
                EXPECT_TRUE(clipped.contains(p)) << "seed 7, case " << i;
            }
        }
    }
}

}  // namespace
// Back-to-back twins: the same place, opposite sides, any starting vertex and
// float rounding within the tolerance; not a face on the same side, not a
// parallel face a little apart, not a face of other size.
TEST(Geometry, BackToBackTwins) {
    Geometry g;
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(1, 1, 0), d(0, 1, 0);
    const std::uint32_t quad = g.add_polygon(std::vector<Vec3>{a, b, c, d});
    const std::uint32_t back = g.add_polygon(std::vector<Vec3>{c, b, a, d});
    const std::uint32_t same_side = g.add_polygon(std::vector<Vec3>{b, c, d, a});
    const std::uint32_t apart = g.add_polygon(std::vector<Vec3>{
        d + Vec3(0, 0, 1e-3f), c + Vec3(0, 0, 1e-3f), b + Vec3(0, 0, 1e-3f),
        a + Vec3(0, 0, 1e-3f)});
    const std::uint32_t smaller =
        g.add_polygon(std::vector<Vec3>{d, 0.5f * (b + c), b, a});
    // A triangle pair from different first vertices (its stored edges round
    // differently) and a sphere.
    const Vec3 p(0.1f, 2.3f, 0.7f), q(1.9f, 2.9f, 0.3f), r(0.4f, 3.7f, 1.3f);
    const std::uint32_t tri = g.add_triangle(p, q, r);
    const std::uint32_t tri_back = g.add_triangle(q, p, r);
    const std::uint32_t ball = g.add_sphere(Vec3(5, 5, 5), 1.0f);
    const std::vector<std::uint32_t> twin = back_to_back_twins(g, 1e-5f);
    ASSERT_EQ(twin.size(), g.size());
    EXPECT_EQ(twin[quad], back);
    EXPECT_EQ(twin[back], quad);  // the least id of quad and same_side
    EXPECT_EQ(twin[same_side], back);
    EXPECT_EQ(twin[apart], kNoPrimitive);
    EXPECT_EQ(twin[smaller], kNoPrimitive);
    EXPECT_EQ(twin[tri], tri_back);
    EXPECT_EQ(twin[tri_back], tri);
    EXPECT_EQ(twin[ball], kNoPrimitive);
}

}  // namespace lcts
