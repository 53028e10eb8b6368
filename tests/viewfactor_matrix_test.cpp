// View-factor matrices: named surfaces, closed forms in an enclosure, an
// obstructed pair against brute-force Monte Carlo, and enforcement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <tuple>

#include "lcts/geometry/polygon.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/load.h"
#include "lcts/viewfactor/viewfactors.h"
#include "viewfactor_closed_forms.h"

namespace {

using lcts::Vec3;

lcts::Scene obj(const std::string& text) {
    std::istringstream in(text);
    return lcts::load_obj(in, "test.obj", ".");
}

// The unit cube's corners, and its bottom and top faces facing each other.
const std::string kCorners = R"(v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
)";
const std::string kBottomAndTop = kCorners + R"(o bottom
f 1 2 3 4
o top
f 5 8 7 6
)";

// A unit cube with its faces facing inward, one object per face.
const std::string kCube = kBottomAndTop + R"(o front
f 1 5 6 2
o back
f 4 3 7 8
o left
f 1 4 8 5
o right
f 2 6 7 3
)";

lcts::ViewFactorMatrix compute(const lcts::Scene& scene, const lcts::SurfaceSet& set,
                               lcts::VisibilityMethod method, double eps = 1e-4,
                               int max_depth = 10) {
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    lcts::ViewFactorParams params;
    params.visibility = method;
    params.eps = eps;
    params.max_depth = max_depth;
    return lcts::compute_view_factors(set, scene.geometry, &tree, params);
}

std::size_t index_of(const lcts::ViewFactorMatrix& m, const std::string& name) {
    for (std::size_t i = 0; i < m.size(); ++i)
        if (m.names[i] == name) return i;
    ADD_FAILURE() << "no surface " << name;
    return 0;
}

TEST(Surfaces, GroupingByObjectGroupMaterialAndPolygon) {
    const lcts::Scene scene = obj(R"(v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 2 0 0
v 2 1 0
f 1 2 3
o slab
g left
f 1 3 4
g right
f 2 5 6 3
o slab2
f 2 5 6
)");
    using G = lcts::SurfaceGrouping;
    auto names = [&](G g) {
        std::vector<std::string> out;
        for (const lcts::Surface& s : lcts::make_surfaces(scene, g).surfaces)
            out.push_back(s.name);
        return out;
    };
    EXPECT_EQ(names(G::Object), (std::vector<std::string>{"line7", "slab", "slab2"}));
    EXPECT_EQ(names(G::Group), (std::vector<std::string>{"line7", "left", "right"}));
    EXPECT_EQ(names(G::Material), (std::vector<std::string>{"default"}));
    EXPECT_EQ(names(G::Polygon),
              (std::vector<std::string>{"line7", "slab.1", "slab.2", "slab2.1"}));
    const lcts::SurfaceSet by_object = lcts::make_surfaces(scene, G::Object);
    EXPECT_NEAR(by_object.surfaces[1].area, 1.5, 1e-6);
    EXPECT_EQ(by_object.surfaces[1].pieces.size(), 2u);
    EXPECT_EQ(lcts::parse_grouping("material"), G::Material);
    EXPECT_FALSE(lcts::parse_grouping("mesh"));
}

TEST(Surfaces, ConcavePolygonsBecomeConvexPieces) {
    // An L-shaped hexagon, area 3: its four ear-clipped triangles merge into
    // two convex pieces, the fewest there can be.
    const lcts::Scene scene = obj(R"(v 0 0 0
v 2 0 0
v 2 1 0
v 1 1 0
v 1 2 0
v 0 2 0
o L
f 1 2 3 4 5 6
)");
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    ASSERT_EQ(set.surfaces.size(), 1u);
    EXPECT_EQ(set.pieces.size(), 2u);
    for (const lcts::SurfacePiece& p : set.pieces)
        EXPECT_TRUE(lcts::is_convex_polygon(p.vertices, p.normal));
    EXPECT_NEAR(set.surfaces[0].area, 3.0, 1e-6);
}

TEST(ViewFactorMatrix, UnitCubeMatchesTheClosedForms) {
    const lcts::Scene scene = obj(kCube);
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    for (auto method : {lcts::VisibilityMethod::Shaft, lcts::VisibilityMethod::Kd,
                        lcts::VisibilityMethod::Hlcts}) {
        lcts::ViewFactorMatrix m = compute(scene, set, method);
        ASSERT_EQ(m.size(), 6u);
        const double adjacent = lcts::test::perpendicular_rectangles(1, 1, 1);
        const double opposite = lcts::test::parallel_rectangles(1, 1, 1);
        EXPECT_NEAR(m.f(index_of(m, "bottom"), index_of(m, "top")), opposite, 1e-9);
        EXPECT_NEAR(m.f(index_of(m, "bottom"), index_of(m, "left")), adjacent, 1e-9);
        EXPECT_NEAR(m.f(index_of(m, "front"), index_of(m, "back")), opposite, 1e-9);
        EXPECT_EQ(m.f(0, 0), 0.0);
        const lcts::ViewFactorReport r =
            lcts::enforce_view_factors(m, lcts::Enforcement::Closure);
        EXPECT_LT(r.max_row_sum_error_before, 1e-9);
        EXPECT_LT(r.max_reciprocity_error_before, 1e-9);
        EXPECT_LT(r.max_row_sum_error_after, 1e-12);
        EXPECT_LT(r.max_reciprocity_error_after, 1e-12);
    }
}

TEST(ViewFactorMatrix, SubdividedWallsStillClose) {
    // The cube with each face cut into a 3×3 grid (polygon grouping): pairs in
    // one plane exchange nothing, every row sums to 1 before enforcement.
    std::ostringstream s;
    int v = 0;
    auto quad = [&](Vec3 o, Vec3 u, Vec3 w) {
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) {
                const Vec3 p = o + (i / 3.0f) * u + (j / 3.0f) * w;
                const Vec3 du = u / 3.0f, dw = w / 3.0f;
                for (const Vec3& c : {p, Vec3(p + du), Vec3(p + du + dw), Vec3(p + dw)})
                    s << "v " << c.x() << ' ' << c.y() << ' ' << c.z() << '\n';
                s << "f " << v + 1 << ' ' << v + 2 << ' ' << v + 3 << ' ' << v + 4
                  << '\n';
                v += 4;
            }
    };
    quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0});  // z = 0, normal +z
    quad({0, 0, 1}, {0, 1, 0}, {1, 0, 0});  // z = 1, normal −z
    quad({0, 0, 0}, {0, 0, 1}, {1, 0, 0});  // y = 0, normal +y
    quad({0, 1, 0}, {1, 0, 0}, {0, 0, 1});  // y = 1, normal −y
    quad({0, 0, 0}, {0, 1, 0}, {0, 0, 1});  // x = 0, normal +x
    quad({1, 0, 0}, {0, 0, 1}, {0, 1, 0});  // x = 1, normal −x
    const lcts::Scene scene = obj(s.str());
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Polygon);
    ASSERT_EQ(set.surfaces.size(), 54u);
    lcts::ViewFactorMatrix m = compute(scene, set, lcts::VisibilityMethod::Shaft);
    // Nothing lies between the pieces: every pair is exact, with no error,
    // although each pair's segments pass the neighbours on its walls.
    EXPECT_EQ(m.stats.pairs_above_eps, 0u);
    EXPECT_EQ(*std::max_element(m.bound.begin(), m.bound.end()), 0.0);
    const lcts::ViewFactorReport r =
        lcts::enforce_view_factors(m, lcts::Enforcement::Closure);
    // Float vertices (thirds) limit the areas' accuracy to about 1e-7.
    EXPECT_LT(r.max_row_sum_error_before, 1e-6);
    EXPECT_LT(r.max_reciprocity_error_before, 1e-6);
    EXPECT_LT(r.max_row_sum_error_after, 1e-9);
    EXPECT_LT(r.max_reciprocity_error_after, 1e-9);
}

TEST(ViewFactorMatrix, TheFloorUnderABoxIsNoPartOfIt) {
    // A 4×4×4 room facing inward with a unit box, open below, standing on its
    // floor (z = 0). The floor under the box radiates nothing: the floor's
    // area is 15, and every row sums to 1 (the floor's would be 15/16 if the
    // footprint were kept).
    const lcts::Scene scene = obj(R"(v 0 0 0
v 4 0 0
v 4 4 0
v 0 4 0
v 0 0 4
v 4 0 4
v 4 4 4
v 0 4 4
v 1.5 1.5 0
v 2.5 1.5 0
v 2.5 2.5 0
v 1.5 2.5 0
v 1.5 1.5 1
v 2.5 1.5 1
v 2.5 2.5 1
v 1.5 2.5 1
o floor
f 1 2 3 4
o ceiling
f 5 8 7 6
o walls
f 1 5 6 2
f 4 3 7 8
f 1 4 8 5
f 2 6 7 3
o box
f 13 14 15 16
f 9 10 14 13
f 11 12 16 15
f 12 9 13 16
f 10 11 15 14
)");
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    ASSERT_EQ(set.surfaces.size(), 4u);
    EXPECT_NEAR(set.surfaces[0].area, 15.0, 1e-5);
    EXPECT_NEAR(set.surfaces[3].area, 5.0, 1e-5);
    lcts::ViewFactorMatrix m = compute(scene, set, lcts::VisibilityMethod::Kd);
    const lcts::ViewFactorReport r =
        lcts::enforce_view_factors(m, lcts::Enforcement::None);
    for (std::size_t i = 0; i < m.size(); ++i)
        EXPECT_NEAR(r.row_sum_before[i], 1.0, 2e-3) << m.names[i];
    // The box sees no part of itself, and nothing but the room.
    EXPECT_EQ(m.f(3, 3), 0.0);
}

// Monte Carlo reference for bottom square [0,1]² at z = 0 (up) to top square
// at z = 1 (down), with a blocker square [bx0,bx1]×[by0,by1] at z = 0.5: the
// mean of A_top · cos cos / (π r²) over uniform point pairs that the blocker
// leaves visible, and its standard error.
std::pair<double, double> monte_carlo(double bx0, double bx1, double by0, double by1,
                                      int n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double sum = 0.0, sum2 = 0.0;
    for (int k = 0; k < n; ++k) {
        const double x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
        const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
        const bool blocked = mx > bx0 && mx < bx1 && my > by0 && my < by1;
        const double r2 = (x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + 1.0;
        const double f = blocked ? 0.0 : 1.0 / (std::numbers::pi * r2 * r2);
        sum += f;
        sum2 += f * f;
    }
    const double mean = sum / n;
    const double var = (sum2 / n - mean * mean) / (n - 1);
    return {mean, std::sqrt(var)};
}

TEST(ViewFactorMatrix, ObstructedPairAgainstMonteCarlo) {
    // Bottom and top unit squares one apart, with a double-sided blocker
    // (two opposite squares) half way up.
    const std::string text = kBottomAndTop + R"(v 0.2 0.3 0.5
v 0.7 0.3 0.5
v 0.7 0.9 0.5
v 0.2 0.9 0.5
o blocker
f 9 10 11 12
f 12 11 10 9
)";
    const lcts::Scene scene = obj(text);
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    const auto [ref, se] = monte_carlo(0.2, 0.7, 0.3, 0.9, 4'000'000, 17);
    for (auto method : {lcts::VisibilityMethod::Shaft, lcts::VisibilityMethod::Kd}) {
        const double eps = 2e-4;
        const lcts::ViewFactorMatrix m = compute(scene, set, method, eps, 14);
        EXPECT_EQ(m.stats.pairs_above_eps, 0u);
        const std::size_t b = index_of(m, "bottom"), t = index_of(m, "top");
        const double f = m.f(b, t);
        EXPECT_LT(f, 0.6 * lcts::test::parallel_rectangles(1, 1, 1));  // it matters
        // The estimated error met eps, and F lies within four standard errors
        // (reference and estimate combined) of the reference.
        const double estimate = m.bound[b * m.size() + t];
        EXPECT_LE(estimate, eps);
        EXPECT_NEAR(f, ref, 4 * std::hypot(se, estimate))
            << lcts::method_name(method) << ": reference " << ref << " ± " << se
            << ", estimate ± " << estimate;
        // Reciprocity holds by construction (one estimate per pair).
        EXPECT_NEAR(m.f(0, 1) * m.area[0], m.f(1, 0) * m.area[1], 1e-12);
    }
}

TEST(ViewFactorMatrix, PairsAtTheDepthLimitAreUnbiased) {
    // The bottom square as 32 × 32 polygons under a small blocker, at depth
    // limit 0: every piece pair is estimated once and never split, and most
    // see a few per cent of the top blocked, so their first samples often all
    // agree. Their sum must still be the Monte Carlo value, from exact shadows
    // (with the kd-tree; the kernel varies over each piece-to-top pair) and
    // from segments (without).
    std::ostringstream text;
    const int k = 32;
    for (int y = 0; y <= k; ++y)
        for (int x = 0; x <= k; ++x)
            text << "v " << double(x) / k << ' ' << double(y) / k << " 0\n";
    text << "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
            "v 0.44 0.44 0.5\nv 0.56 0.44 0.5\nv 0.56 0.56 0.5\nv 0.44 0.56 0.5\n";
    const int top = (k + 1) * (k + 1) + 1;
    text << "o bottom\n";
    for (int y = 0; y < k; ++y)
        for (int x = 0; x < k; ++x) {
            const int v = y * (k + 1) + x + 1;
            text << "f " << v << ' ' << v + 1 << ' ' << v + k + 2 << ' ' << v + k + 1
                 << '\n';
        }
    text << "o top\nf " << top << ' ' << top + 3 << ' ' << top + 2 << ' ' << top + 1
         << "\no blocker\nf " << top + 4 << ' ' << top + 5 << ' ' << top + 6 << ' '
         << top + 7 << "\nf " << top + 7 << ' ' << top + 6 << ' ' << top + 5 << ' '
         << top + 4 << '\n';
    const lcts::Scene scene = obj(text.str());
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    const auto [ref, se] = monte_carlo(0.44, 0.56, 0.44, 0.56, 4'000'000, 29);
    lcts::ViewFactorParams params;
    params.visibility = lcts::VisibilityMethod::Kd;
    params.max_depth = 0;
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    for (const lcts::KdTree* with : {&tree, static_cast<const lcts::KdTree*>(nullptr)}) {
        const lcts::ViewFactorMatrix m =
            lcts::compute_view_factors(set, scene.geometry, with, params);
        const std::size_t b = index_of(m, "bottom"), t = index_of(m, "top");
        const double estimate = m.bound[b * m.size() + t];
        EXPECT_LT(m.f(b, t),
                  0.98 * lcts::test::parallel_rectangles(1, 1, 1));  // it matters
        EXPECT_NEAR(m.f(b, t), ref, 4 * std::hypot(se, estimate))
            << (with ? "shadows" : "segments") << ": reference " << ref << " ± " << se
            << ", estimate ± " << estimate;
    }
}

// A lat-long tessellated sphere of radius r as OBJ object `name`, faces
// facing outward (or inward), `rings` × 2·rings quads (triangles at the poles).
void sphere_obj(std::ostringstream& s, int& base, const char* name, double r, int rings,
                bool inward) {
    const int segs = 2 * rings;
    s << "o " << name << '\n';
    for (int i = 0; i <= rings; ++i) {
        const double th = std::numbers::pi * i / rings;
        for (int j = 0; j < segs; ++j) {
            const double ph = 2 * std::numbers::pi * j / segs;
            s << "v " << r * std::sin(th) * std::cos(ph) << ' '
              << r * std::sin(th) * std::sin(ph) << ' ' << r * std::cos(th) << '\n';
        }
    }
    auto at = [&](int i, int j) { return base + i * segs + (j % segs) + 1; };
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segs; ++j) {
            std::vector<int> f;
            // Counter-clockwise seen from outside.
            if (i > 0) f.push_back(at(i, j));
            f.push_back(at(i + 1, j));
            f.push_back(at(i + 1, j + 1));
            if (i + 1 < rings || i == 0) f.push_back(at(i, j + 1));
            if (i + 1 == rings && i > 0) f = {at(i, j), at(i + 1, j), at(i, j + 1)};
            if (i == 0) f = {at(0, j), at(1, j), at(1, j + 1)};
            if (inward) std::reverse(f.begin(), f.end());
            s << 'f';
            for (int k : f) s << ' ' << k;
            s << '\n';
        }
    }
    base += (rings + 1) * segs;
}

TEST(ViewFactorMatrix, ABlockerOutsideThePairsHullCostsNoRays) {
    // Bottom and top unit squares one apart, and a triangle beside them whose
    // box reaches into the cube between them though the triangle does not:
    // a shaft candidate, but it hides nothing, so every pair is exact.
    const std::string text = kBottomAndTop + R"(v 0.9 -0.5 0.5
v 1.5 0.1 0.5
v 1.5 -0.5 0.5
o fin
f 9 10 11
)";
    const lcts::Scene scene = obj(text);
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    for (auto method : {lcts::VisibilityMethod::Shaft, lcts::VisibilityMethod::Kd}) {
        const lcts::ViewFactorMatrix m = compute(scene, set, method);
        EXPECT_EQ(m.stats.rays, 0u) << lcts::method_name(method);
        const std::size_t b = index_of(m, "bottom"), t = index_of(m, "top");
        EXPECT_NEAR(m.f(b, t), lcts::test::parallel_rectangles(1, 1, 1), 1e-12);
        EXPECT_EQ(m.bound[b * m.size() + t], 0.0);
    }
}

TEST(ViewFactorMatrix, SphereInsideASphere) {
    std::ostringstream s;
    int base = 0;
    sphere_obj(s, base, "inner", 1.0, 6, false);
    sphere_obj(s, base, "outer", 2.0, 6, true);
    const lcts::Scene scene = obj(s.str());
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    ASSERT_EQ(set.surfaces.size(), 2u);
    const double eps = 1e-3;
    lcts::ViewFactorMatrix m =
        compute(scene, set, lcts::VisibilityMethod::Shaft, eps, 12);
    const double a1 = m.area[0], a2 = m.area[1];
    // The convex inner sphere sees only the outer one; reciprocity gives
    // F(outer→inner) and closure F(outer→outer). Before enforcement each
    // lies within four estimated errors, and the estimates within eps.
    EXPECT_EQ(m.stats.pairs_above_eps, 0u);
    EXPECT_EQ(m.f(0, 0), 0.0);
    for (const auto& [i, j, exact] :
         {std::tuple{0, 1, 1.0}, {1, 0, a1 / a2}, {1, 1, 1.0 - a1 / a2}}) {
        const double bound = m.bound[static_cast<std::size_t>(i * 2 + j)];
        EXPECT_LE(bound, eps) << i << j;
        EXPECT_NEAR(m.f(i, j), exact, 4 * bound + 1e-6)
            << i << j << " estimate " << bound;
    }
    const lcts::ViewFactorReport r =
        lcts::enforce_view_factors(m, lcts::Enforcement::Closure);
    EXPECT_LT(r.max_row_sum_error_after, 1e-9);
    EXPECT_NEAR(m.f(1, 1), 1.0 - a1 / a2, 4 * eps);
}

TEST(ViewFactorMatrix, ClosureKeepsFNonNegativeAndZerosZero) {
    const lcts::Scene scene = obj(kCube);
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    lcts::ViewFactorMatrix m = compute(scene, set, lcts::VisibilityMethod::Shaft);
    // Perturb by up to ±30 % without symmetry, and make one entry tiny while
    // its row is far too large, so a plain least-squares step would go negative.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (double& f : m.F)
        if (f > 0.0) f *= 1.0 + u(rng);
    m.f(0, 2) = 1e-6;
    m.f(0, 1) = 0.9;
    const lcts::ViewFactorReport r =
        lcts::enforce_view_factors(m, lcts::Enforcement::Closure);
    EXPECT_GT(r.max_row_sum_error_before, 0.1);
    EXPECT_LT(r.max_row_sum_error_after, 1e-10);
    EXPECT_LT(r.max_reciprocity_error_after, 1e-10);
    for (std::size_t i = 0; i < m.size(); ++i) {
        EXPECT_EQ(m.f(i, i), 0.0);
        for (std::size_t j = 0; j < m.size(); ++j) EXPECT_GE(m.f(i, j), 0.0);
    }
    // Reciprocity only: A_i F_ij = A_j F_ji, rows untouched otherwise.
    lcts::ViewFactorMatrix m2 = compute(scene, set, lcts::VisibilityMethod::Shaft);
    m2.f(0, 1) *= 1.1;
    const lcts::ViewFactorReport r2 =
        lcts::enforce_view_factors(m2, lcts::Enforcement::Reciprocity);
    EXPECT_NEAR(r2.max_reciprocity_error_before, 0.1 / 1.1, 1e-9);
    EXPECT_LT(r2.max_reciprocity_error_after, 1e-15);
}

TEST(ViewFactorMatrix, DeterministicAcrossRuns) {
    const lcts::Scene scene = obj(kCube);
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    const auto a = compute(scene, set, lcts::VisibilityMethod::Shaft);
    const auto b = compute(scene, set, lcts::VisibilityMethod::Shaft);
    EXPECT_EQ(a.F, b.F);
}

}  // namespace
