// Convex polygon subtraction against brute force: random convex polygons and
// cuts in a tilted plane, the pieces checked point by point (every point of
// poly \ cut in exactly one piece, none of poly ∩ cut in any) and by area.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "lcts/geometry/polygon.h"

namespace lcts {
namespace {

// A plane frame: origin, two unit axes, their normal.
struct Frame {
    Vec3d o, u, v, n;
    Vec3d at(double x, double y) const { return o + x * u + y * v; }
};

Frame tilted_frame() {
    const Vec3d u = Vec3d(1, 0.3, -0.2).normalized();
    const Vec3d v = u.cross(Vec3d(0.1, 0.2, 1)).cross(u).normalized();
    return {Vec3d(0.5, -2, 3), u, v, u.cross(v)};
}

// A random convex polygon: points on an ellipse at sorted random angles,
// counter-clockwise about the frame's normal.
std::vector<Vec3d> random_convex(const Frame& f, std::mt19937& rng, double cx, double cy,
                                 double r) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const int n = 3 + static_cast<int>(rng() % 6);
    std::vector<double> angle(n);
    for (double& a : angle) a = 2 * std::numbers::pi * unit(rng);
    std::sort(angle.begin(), angle.end());
    const double rx = r * (0.5 + unit(rng)), ry = r * (0.5 + unit(rng));
    std::vector<Vec3d> out;
    for (double a : angle) out.push_back(f.at(cx + rx * std::cos(a), cy + ry * std::sin(a)));
    return out;
}

// `count` random convex cuts over the square [-1, 1]² of the frame's plane and
// around it: they overlap each other, stick out of the square or miss it.
std::vector<std::vector<Vec3d>> random_footprints(const Frame& f, std::mt19937& rng,
                                                  int count) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<std::vector<Vec3d>> cuts;
    for (int k = 0; k < count; ++k)
        cuts.push_back(random_convex(f, rng, 2.4 * unit(rng) - 1.2, 2.4 * unit(rng) - 1.2,
                                     0.02 + 0.1 * unit(rng)));
    return cuts;
}

// Strictly inside a convex loop counter-clockwise about n, by more than `margin`.
bool inside(const std::vector<Vec3d>& loop, const Vec3d& n, const Vec3d& p,
            double margin) {
    for (std::size_t i = 0; i < loop.size(); ++i) {
        const Vec3d e = loop[(i + 1) % loop.size()] - loop[i];
        if (n.cross(e).normalized().dot(p - loop[i]) <= margin) return false;
    }
    return true;
}

double area(const std::vector<Vec3d>& loop, const Vec3d& n) {
    Vec3d s = Vec3d::Zero();
    for (std::size_t i = 0; i < loop.size(); ++i)
        s += loop[i].cross(loop[(i + 1) % loop.size()]);
    return 0.5 * s.dot(n);
}

// poly ∩ cut by Sutherland–Hodgman against each of the cut's edge lines.
std::vector<Vec3d> intersect(std::vector<Vec3d> poly, const std::vector<Vec3d>& cut,
                             const Vec3d& n) {
    for (std::size_t i = 0; i < cut.size() && !poly.empty(); ++i) {
        const Vec3d a = cut[i], side = n.cross(cut[(i + 1) % cut.size()] - a);
        std::vector<Vec3d> kept;
        for (std::size_t k = 0; k < poly.size(); ++k) {
            const Vec3d p = poly[k], q = poly[(k + 1) % poly.size()];
            const double dp = side.dot(p - a), dq = side.dot(q - a);
            if (dp >= 0) kept.push_back(p);
            if ((dp >= 0) != (dq >= 0)) kept.push_back(p + dp / (dp - dq) * (q - p));
        }
        poly = kept;
    }
    return poly;
}

TEST(Polygon, SubtractConvexMatchesPointClassification) {
    const Frame f = tilted_frame();
    const double tol = 1e-9;
    for (std::uint32_t seed = 0; seed < 300; ++seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        const std::vector<Vec3d> poly = random_convex(f, rng, 0, 0, 1.0);
        const std::vector<Vec3d> cut =
            random_convex(f, rng, 2 * unit(rng) - 1, 2 * unit(rng) - 1, 0.6);
        const auto pieces = subtract_convex_polygon(poly, cut, f.n, tol);
        double sum = 0.0;
        for (const auto& p : pieces) {
            ASSERT_GE(p.size(), 3u) << "seed " << seed;
            EXPECT_GT(area(p, f.n), 0.0) << "seed " << seed;
            std::vector<Vec3> pf;
            for (const Vec3d& x : p) pf.push_back(x.cast<float>());
            EXPECT_TRUE(is_convex_polygon(pf, f.n, 1e-6)) << "seed " << seed;
            sum += area(p, f.n);
        }
        // Points of poly: in no piece when inside the cut, else in exactly one
        // (points within 1e-6 of any boundary are skipped).
        for (int k = 0; k < 2000; ++k) {
            const Vec3d x = f.at(4 * unit(rng) - 2, 4 * unit(rng) - 2);
            if (!inside(poly, f.n, x, 1e-6)) continue;
            const bool covered = inside(cut, f.n, x, 1e-6);
            int hits = 0, near = 0;
            for (const auto& p : pieces) {
                hits += inside(p, f.n, x, 1e-6);
                near += inside(p, f.n, x, -1e-6);
            }
            if (covered) {
                EXPECT_EQ(hits, 0) << "seed " << seed;
            } else if (!inside(cut, f.n, x, -1e-6)) {
                EXPECT_EQ(near, 1) << "seed " << seed;
            }
        }
        // Area: poly less poly ∩ cut.
        const std::vector<Vec3d> common = intersect(poly, cut, f.n);
        const double removed = common.size() >= 3 ? area(common, f.n) : 0.0;
        EXPECT_NEAR(sum, area(poly, f.n) - removed, 1e-9) << "seed " << seed;
    }
}

// Many cuts at once (a floor around hundreds of footprints): exactly the
// pieces, in the same order, of cutting every piece left by each cut in turn,
// on a tilted plane; cuts overlap each other, stick out of the floor or miss it.
TEST(Polygon, SubtractManyCutsEqualsCuttingEveryPieceInTurn) {
    const Frame f = tilted_frame();
    const double tol = 1e-9;
    for (std::uint32_t seed = 0; seed < 4; ++seed) {
        std::mt19937 rng(seed);
        const std::vector<std::vector<Vec3d>> floor = {
            {f.at(-1, -1), f.at(0.2, -1), f.at(0.2, 1), f.at(-1, 1)},
            {f.at(0.2, -1), f.at(1, -1), f.at(1, 1), f.at(0.2, 1)}};
        const std::vector<std::vector<Vec3d>> cuts = random_footprints(f, rng, 300);
        std::vector<std::vector<Vec3d>> expect = floor;
        for (const auto& cut : cuts) {
            std::vector<std::vector<Vec3d>> rest;
            for (const auto& p : expect)
                for (auto& r : subtract_convex_polygon(p, cut, f.n, tol))
                    rest.push_back(std::move(r));
            expect = std::move(rest);
        }
        const auto got = subtract_convex_polygons(floor, cuts, f.n, tol);
        ASSERT_GT(expect.size(), 300u) << "seed " << seed;
        EXPECT_EQ(got, expect) << "seed " << seed;
    }
}

// Merging the pieces a floor leaves around many footprints: fewer pieces, each
// convex, covering every sampled point of the floor exactly as the unmerged
// pieces do (once, or not at all under a footprint), with the same area.
TEST(Polygon, MergedPiecesCoverTheSameRegionConvexly) {
    const Frame f = tilted_frame();
    const double tol = 1e-9;
    for (std::uint32_t seed = 0; seed < 4; ++seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        const std::vector<std::vector<Vec3d>> floor = {
            {f.at(-1, -1), f.at(1, -1), f.at(1, 1), f.at(-1, 1)}};
        const std::vector<std::vector<Vec3d>> cuts = random_footprints(f, rng, 40);
        const auto pieces = subtract_convex_polygons(floor, cuts, f.n, tol);
        const auto merged = merge_convex_pieces(pieces, f.n, tol);
        EXPECT_LT(merged.size(), pieces.size()) << "seed " << seed;
        double sum_pieces = 0.0, sum_merged = 0.0;
        for (const auto& p : pieces) sum_pieces += area(p, f.n);
        for (const auto& p : merged) {
            sum_merged += area(p, f.n);
            const std::size_t n = p.size();
            for (std::size_t i = 0; i < n; ++i) {
                const Vec3d e0 = p[(i + 1) % n] - p[i],
                            e1 = p[(i + 2) % n] - p[(i + 1) % n];
                EXPECT_GT(e0.cross(e1).dot(f.n), 0.0) << "seed " << seed;
            }
        }
        EXPECT_NEAR(sum_merged, sum_pieces, 1e-12) << "seed " << seed;
        for (int k = 0; k < 2000; ++k) {
            const Vec3d x = f.at(2 * unit(rng) - 1, 2 * unit(rng) - 1);
            int before = 0, after = 0;
            for (const auto& p : pieces) before += inside(p, f.n, x, 1e-9);
            for (const auto& p : merged) after += inside(p, f.n, x, 1e-9);
            if (before > 1) continue;  // on a shared edge
            EXPECT_EQ(after, before) << "seed " << seed;
        }
    }
}

TEST(Polygon, SubtractConvexSpecialCases) {
    const Frame f = tilted_frame();
    auto square = [&](double x0, double y0, double x1, double y1) {
        return std::vector<Vec3d>{f.at(x0, y0), f.at(x1, y0), f.at(x1, y1), f.at(x0, y1)};
    };
    const std::vector<Vec3d> floor = square(0, 0, 4, 3);
    // A hole in the middle: four pieces, the floor's area less the hole's.
    const auto holed = subtract_convex_polygon(floor, square(1, 1, 2, 2), f.n, 1e-9);
    ASSERT_EQ(holed.size(), 4u);
    double sum = 0.0;
    for (const auto& p : holed) sum += area(p, f.n);
    EXPECT_NEAR(sum, 12.0 - 1.0, 1e-9);
    // Disjoint, touching along an edge, or overlapping by less than the
    // tolerance: the polygon itself, unchanged.
    for (const auto& cut : {square(5, 0, 6, 1), square(4, 0, 5, 1), square(3.9999999, 0, 5, 1)}) {
        const auto same = subtract_convex_polygon(floor, cut, f.n, 1e-6);
        ASSERT_EQ(same.size(), 1u);
        EXPECT_EQ(same[0], floor);
    }
    // Covered entirely: nothing left.
    EXPECT_TRUE(subtract_convex_polygon(floor, square(-1, -1, 5, 4), f.n, 1e-9).empty());
    // A cut along the floor's edge: a notch, one piece fewer than a hole, and
    // no sliver along the shared edge.
    const auto notched = subtract_convex_polygon(floor, square(1, 0, 2, 1), f.n, 1e-9);
    EXPECT_EQ(notched.size(), 3u);
    sum = 0.0;
    for (const auto& p : notched) sum += area(p, f.n);
    EXPECT_NEAR(sum, 11.0, 1e-9);
    // Several cuts, one overlapping the other: what neither covers is left.
    const std::vector<std::vector<Vec3d>> cuts = {square(1, 1, 2, 2), square(1.5, 1, 3, 2)};
    sum = 0.0;
    for (const auto& p : subtract_convex_polygons({floor}, cuts, f.n, 1e-9)) sum += area(p, f.n);
    EXPECT_NEAR(sum, 12.0 - 2.0, 1e-9);
    // A cut with a repeated corner (a clipped polygon's zero-length edge) cuts
    // as the cut without it.
    std::vector<Vec3d> repeated = square(1, 1, 2, 2);
    repeated.insert(repeated.begin() + 2, repeated[2]);
    EXPECT_EQ(subtract_convex_polygon(floor, repeated, f.n, 1e-9),
              subtract_convex_polygon(floor, square(1, 1, 2, 2), f.n, 1e-9));
    EXPECT_TRUE(subtract_convex_polygon(
                    floor,
                    [&] {
                        std::vector<Vec3d> all = square(-1, -1, 5, 4);
                        all.push_back(all.back());
                        return all;
                    }(),
                    f.n, 1e-9)
                    .empty());
    // A cut off the floor's plane by rounding (the plane is axis-aligned, so
    // the boxes of the two are flat and would miss each other) still cuts.
    const auto flat = [](double y) {
        return std::vector<Vec3d>{{0, y, 0}, {0, y, 3}, {4, y, 3}, {4, y, 0}};
    };
    const Vec3d up(0, 1, 0);
    EXPECT_TRUE(subtract_convex_polygons(
                    {flat(0.7388166785240173)},
                    std::vector<std::vector<Vec3d>>{flat(0.7388166785240174)}, up, 1e-9)
                    .empty());
}

}  // namespace
}  // namespace lcts
