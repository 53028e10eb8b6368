// Shaft geometry against brute force: hull planes, classification, box shafts.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "lcts/geometry/primitives.h"
#include "lcts/shaft/shaft.h"

namespace lcts {
namespace {

// A random convex quad (a planar parallelogram-like shape) or triangle.
std::vector<Vec3> random_convex_polygon(std::mt19937& rng, int n) {
    std::uniform_real_distribution<float> u(-1, 1);
    const Vec3 c(u(rng) * 3, u(rng) * 3, u(rng) * 3);
    Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    b = (b - b.dot(a) / a.squaredNorm() * a).normalized() * (0.3f + std::abs(u(rng)));
    std::vector<Vec3> poly;
    for (int i = 0; i < n; ++i) {
        const float ang = 2.0f * 3.14159265f * (i + 0.3f * std::abs(u(rng))) / n;
        poly.push_back(c + std::cos(ang) * a + std::sin(ang) * b);
    }
    return poly;
}

// Brute force: every plane through three of the points that has all points on
// one side.
std::vector<Plane> brute_hull_planes(const std::vector<Vec3>& pts) {
    std::vector<Plane> planes;
    double scale = 0, magnitude = 0;
    for (const Vec3& a : pts) {
        magnitude = std::max(magnitude, double(a.cwiseAbs().maxCoeff()));
        for (const Vec3& b : pts) scale = std::max(scale, double((a - b).norm()));
    }
    const double tol = 1e-6 * std::max(scale, magnitude);
    for (size_t i = 0; i < pts.size(); ++i)
        for (size_t j = i + 1; j < pts.size(); ++j)
            for (size_t k = j + 1; k < pts.size(); ++k) {
                const Vec3d a = pts[i].cast<double>(), b = pts[j].cast<double>(),
                            c = pts[k].cast<double>();
                Vec3d n = (b - a).cross(c - a);
                if (n.norm() < 1e-9 * scale * scale) continue;
                n.normalize();
                double d = n.dot(a);
                int above = 0, below = 0;
                for (const Vec3& p : pts) {
                    const double s = n.dot(p.cast<double>()) - d;
                    above += s > tol;
                    below += s < -tol;
                }
                if (above && below) continue;
                if (above) {
                    n = -n;
                    d = -d;
                }
                bool dup = false;
                for (const Plane& q : planes)
                    dup |= q.n.dot(n) > 1 - 1e-12 && std::abs(q.d - d) <= tol;
                if (!dup) planes.push_back({n, d});
            }
    return planes;
}

TEST(Shaft, PolygonShaftPlanesMatchBruteForceHull) {
    for (unsigned seed = 1; seed <= 500; ++seed) {
        std::mt19937 rng(seed);
        const auto p = random_convex_polygon(rng, 3 + seed % 2);
        const auto q = random_convex_polygon(rng, 3 + (seed / 2) % 2);
        const Shaft shaft = polygon_shaft(p, q, 0.0);
        std::vector<Vec3> all = p;
        all.insert(all.end(), q.begin(), q.end());
        const auto brute = brute_hull_planes(all);
        // The same set of supporting planes, up to near-duplicates (facets
        // that are coplanar within rounding may appear once or twice).
        auto same = [](const Plane& a, const Plane& b) {
            return a.n.dot(b.n) > 1 - 1e-5 && std::abs(a.d - b.d) < 1e-3;
        };
        for (const Plane& b : brute) {
            bool found = false;
            for (const Plane& s : shaft.planes()) found |= same(s, b);
            EXPECT_TRUE(found) << "seed " << seed << ": hull plane missing";
        }
        for (const Plane& s : shaft.planes()) {
            bool found = false;
            for (const Plane& b : brute) found |= same(s, b);
            EXPECT_TRUE(found) << "seed " << seed << ": plane is not a hull facet";
        }
        EXPECT_LE(shaft.planes().size(), 2 * (p.size() + q.size())) << "seed " << seed;
    }
}

TEST(Shaft, SegmentsBetweenPolygonsAreInside) {
    std::uniform_real_distribution<float> u01(0, 1);
    for (unsigned seed = 1; seed <= 200; ++seed) {
        std::mt19937 rng(seed);
        const auto p = random_convex_polygon(rng, 4);
        const auto q = random_convex_polygon(rng, 3);
        const Shaft shaft = polygon_shaft(p, q, 1e-5);
        for (int s = 0; s < 100; ++s) {
            // Random points of P and Q as convex combinations of a fan.
            auto sample = [&](const std::vector<Vec3>& poly) {
                const size_t i = 1 + rng() % (poly.size() - 2);
                float a = u01(rng), b = u01(rng);
                if (a + b > 1) {
                    a = 1 - a;
                    b = 1 - b;
                }
                return Vec3(poly[0] + a * (poly[i] - poly[0]) +
                            b * (poly[i + 1] - poly[0]));
            };
            const Vec3 x = sample(p), y = sample(q);
            const float t = u01(rng);
            EXPECT_TRUE(shaft.contains(Vec3(x + t * (y - x)))) << "seed " << seed;
        }
    }
}

// Conservative (sampled points of a box called Outside lie outside, of one
// called Inside inside) and exact at the corners: a box is Inside exactly when
// its eight corners lie inside the convex shaft, and Outside exactly when they
// all lie beyond one of its planes or off its extent box on one side. Every
// answer must occur, so a classifier that always says Overlap fails.
TEST(Shaft, ClassificationIsConservativeAndExactAtTheCorners) {
    std::uniform_real_distribution<float> u(-4, 4), u01(0, 1);
    int answers[3] = {0, 0, 0};
    int decided_by_corners[2] = {0, 0};  // outside, inside
    for (unsigned seed = 1; seed <= 300; ++seed) {
        std::mt19937 rng(seed);
        const auto p = random_convex_polygon(rng, 4);
        const auto q = random_convex_polygon(rng, 4);
        const Shaft shaft = polygon_shaft(p, q, 1e-5);
        for (int b = 0; b < 30; ++b) {
            // Boxes of sizes from 1e-3 to 0.3, a third anywhere, the others
            // near a point between the polygons (inside the shaft).
            const float size = 0.3f * std::pow(10.0f, -2.5f * u01(rng));
            Vec3 at(u(rng), u(rng), u(rng));
            if (b % 3 != 0) {
                const Vec3 x = p[rng() % p.size()], y = q[rng() % q.size()];
                const Vec3 mid =
                    0.5f * (p[0] + p[2]) + u01(rng) * (x - 0.5f * (p[0] + p[2]));
                const Vec3 end =
                    0.5f * (q[0] + q[2]) + u01(rng) * (y - 0.5f * (q[0] + q[2]));
                at = mid + u01(rng) * (end - mid) +
                     4.0f * size * Vec3(u(rng), u(rng), u(rng)) / 4.0f;
            }
            Aabb box;
            box.extend(at);
            box.extend(Vec3(at + 2.0f * size * Vec3(u01(rng), u01(rng), u01(rng))));
            const ShaftSide side = shaft.classify(box);
            ++answers[static_cast<int>(side)];
            int inside = 0;
            const int n = 200;
            for (int s = 0; s < n; ++s) {
                const Vec3 x =
                    box.lo +
                    Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(box.extent());
                inside += shaft.contains(x);
            }
            if (side == ShaftSide::Outside) {
                EXPECT_EQ(inside, 0) << "seed " << seed;
            }
            if (side == ShaftSide::Inside) {
                EXPECT_EQ(inside, n) << "seed " << seed;
            }
            // The corners' verdict.
            std::array<Vec3d, 8> corners;
            for (int c = 0; c < 8; ++c)
                corners[c] = Vec3d(c & 1 ? box.hi.x() : box.lo.x(),
                                   c & 2 ? box.hi.y() : box.lo.y(),
                                   c & 4 ? box.hi.z() : box.lo.z());
            bool all_inside = true;
            for (const Vec3d& c : corners) all_inside &= shaft.contains(c.cast<float>());
            bool beyond = false;
            for (const Plane& pl : shaft.planes()) {
                bool all = true;
                for (const Vec3d& c : corners) all &= pl.distance(c) > 0.0;
                beyond |= all;
            }
            for (int k = 0; k < 3; ++k)
                beyond |= box.hi[k] < shaft.box().lo[k] || box.lo[k] > shaft.box().hi[k];
            // The classifier is exactly this corner test, both ways.
            EXPECT_EQ(side == ShaftSide::Inside, all_inside)
                << "seed " << seed << ", box " << b;
            EXPECT_EQ(side == ShaftSide::Outside, beyond)
                << "seed " << seed << ", box " << b;
            decided_by_corners[0] += beyond;
            decided_by_corners[1] += all_inside;
        }
    }
    EXPECT_GT(answers[static_cast<int>(ShaftSide::Outside)], 100);
    EXPECT_GT(answers[static_cast<int>(ShaftSide::Overlap)], 100);
    EXPECT_GT(answers[static_cast<int>(ShaftSide::Inside)], 100);
    EXPECT_GT(decided_by_corners[0], 100);
    EXPECT_GT(decided_by_corners[1], 100);
}

TEST(Shaft, BoxShaftContainsBothBoxesAndTheirHull) {
    std::uniform_real_distribution<float> u(-4, 4), u01(0, 1);
    for (unsigned seed = 1; seed <= 300; ++seed) {
        std::mt19937 rng(seed);
        Aabb a, b;
        a.extend(Vec3(u(rng), u(rng), u(rng)));
        a.extend(Vec3(a.lo + Vec3(u01(rng), u01(rng), u01(rng))));
        b.extend(Vec3(u(rng), u(rng), u(rng)));
        b.extend(Vec3(b.lo + Vec3(u01(rng), u01(rng), u01(rng))));
        const Shaft shaft = box_shaft(a, b, 1e-5);
        EXPECT_LE(shaft.planes().size(), 8u);
        for (int s = 0; s < 100; ++s) {
            const Vec3 x =
                a.lo + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(a.extent());
            const Vec3 y =
                b.lo + Vec3(u01(rng), u01(rng), u01(rng)).cwiseProduct(b.extent());
            EXPECT_TRUE(shaft.contains(Vec3(x + u01(rng) * (y - x)))) << "seed " << seed;
        }
    }
    // One box inside the other: only the extent box.
    const Aabb big{Vec3(0, 0, 0), Vec3(4, 4, 4)}, small{Vec3(1, 1, 1), Vec3(2, 2, 2)};
    EXPECT_TRUE(box_shaft(big, small, 0).planes().empty());
}

TEST(Shaft, FacingAndDegeneratePairs) {
    const std::vector<Vec3> floor{
        {0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}};  // normal -y
    const std::vector<Vec3> floor_up{{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}};  // +y
    const std::vector<Vec3> ceiling{{0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}};   // -y
    const std::vector<Vec3> beside{
        {2, 0, 0}, {2, 0, 1}, {3, 0, 1}, {3, 0, 0}};  // coplanar
    EXPECT_TRUE(polygons_face_each_other(floor_up, ceiling));
    EXPECT_FALSE(polygons_face_each_other(floor, ceiling));
    EXPECT_FALSE(polygons_face_each_other(floor_up, beside));
    // Sharing an edge at a right angle: a wall on x = 0 facing +x.
    const std::vector<Vec3> wall{{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}};
    EXPECT_TRUE(polygons_face_each_other(floor_up, wall));
    const Shaft s = polygon_shaft(floor_up, wall, 0.0);
    EXPECT_TRUE(s.contains(Vec3(0.1f, 0.1f, 0.5f)));
    EXPECT_FALSE(s.contains(Vec3(0.9f, 0.9f, 0.5f)));
    // Coplanar polygons still give a closed (flat) region.
    const Shaft flat = polygon_shaft(floor_up, beside, 0.0);
    EXPECT_TRUE(flat.contains(Vec3(1.5f, 0, 0.5f)));
    EXPECT_FALSE(flat.contains(Vec3(1.5f, 0.1f, 0.5f)));
    EXPECT_FALSE(flat.contains(Vec3(1.5f, 0, 1.5f)));
}

}  // namespace
}  // namespace lcts
