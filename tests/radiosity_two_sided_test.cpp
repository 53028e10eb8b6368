// Sides: a box with outward normals (as a modelling tool's cube) around a
// light goes dark and is flagged; two-sided surfaces light it, for every
// visibility oracle, and a two-sided panel equals two panels facing apart.
#include <gtest/gtest.h>

#include <array>

#include "lcts/kdtree/kdtree.h"
#include "radiosity/orientation_warnings.h"
#include "radiosity/solver.h"
#include "radiosity_test_util.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using test::SceneBuilder;

// A 2 m box whose walls face outwards (counter-clockwise seen from outside),
// and a light quad facing down at `lamp_height` (inside, near the top, by
// default).
SceneBuilder inverted_box(float lamp_height = 1.8f) {
    SceneBuilder sb;
    const auto wall = sb.material(Vec3(0.6f, 0.5f, 0.4f), Vec3::Zero());
    const auto lamp = sb.material(Vec3::Constant(0.3f), Vec3(4, 4, 4));
    const float a = 0.0f, b = 2.0f;
    sb.quad({a, a, a}, {a, a, b}, {a, b, b}, {a, b, a}, wall);  // −x face, n = −x
    sb.quad({b, a, a}, {b, b, a}, {b, b, b}, {b, a, b}, wall);  // +x
    sb.quad({a, a, a}, {b, a, a}, {b, a, b}, {a, a, b}, wall);  // −y
    sb.quad({a, b, a}, {a, b, b}, {b, b, b}, {b, b, a}, wall);  // +y
    sb.quad({a, a, a}, {a, b, a}, {b, b, a}, {b, a, a}, wall);  // −z
    sb.quad({a, a, b}, {b, a, b}, {b, b, b}, {a, b, b}, wall);  // +z
    const float h = lamp_height;
    sb.quad({0.8f, h, 0.8f}, {1.2f, h, 0.8f}, {1.2f, h, 1.2f}, {0.8f, h, 1.2f},
            lamp);  // faces −y
    return sb;
}

SolverParams quick_params() {
    SolverParams p;
    p.eps = 1e-3;
    p.min_area = 1e-3;
    return p;
}

TEST(TwoSided, OutwardBoxGoesDarkAndIsFlagged) {
    const SceneBuilder sb = inverted_box();
    const lcts::KdTree tree(sb.scene.geometry, lcts::KdBuildParams::standard());
    EXPECT_TRUE(lights_enclosed(sb.scene, tree));
    const Solution sol = solve(sb.scene, quick_params(), &tree);
    EXPECT_NEAR(sol.stats.escaped, sol.stats.emitted, 1e-9 * sol.stats.emitted);
    const std::vector<std::string> w = orientation_warnings(sb.scene, sol, tree);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NE(w[0].find("100% of the emitted power escapes"), std::string::npos) << w[0];
    EXPECT_NE(w[1].find("6 surfaces"), std::string::npos) << w[1];
}

// A flat scene encloses nothing, even where its light lies on the scene's
// only surface; an open box without a light neither; nor a closed box under
// an open sky with its light outside, although the centre of the scene's
// bounds lies inside the box (a teapot on a floor).
TEST(TwoSided, FlatAndOpenScenesDoNotEncloseTheirLights) {
    SceneBuilder flat;
    const auto lamp = flat.material(Vec3::Constant(0.3f), Vec3(4, 4, 4));
    flat.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, lamp);
    const lcts::KdTree flat_tree(flat.scene.geometry, lcts::KdBuildParams::standard());
    EXPECT_FALSE(lights_enclosed(flat.scene, flat_tree));
    const Solution sol = solve(flat.scene, quick_params(), &flat_tree);
    EXPECT_TRUE(orientation_warnings(flat.scene, sol, flat_tree).empty());

    SceneBuilder five;
    const auto wall = five.material(Vec3(0.6f, 0.5f, 0.4f), Vec3::Zero());
    const float a = 0.0f, b = 2.0f;
    five.quad({a, a, a}, {a, a, b}, {a, b, b}, {a, b, a}, wall);
    five.quad({b, a, a}, {b, b, a}, {b, b, b}, {b, a, b}, wall);
    five.quad({a, a, a}, {b, a, a}, {b, a, b}, {a, a, b}, wall);
    five.quad({a, b, a}, {a, b, b}, {b, b, b}, {b, b, a}, wall);
    five.quad({a, a, a}, {a, b, a}, {b, b, a}, {b, a, a}, wall);
    const lcts::KdTree five_tree(five.scene.geometry, lcts::KdBuildParams::standard());
    EXPECT_FALSE(lights_enclosed(five.scene, five_tree));

    // The inverted box (closed, facing out) stands on a floor of [−2, 4]² at
    // y = 0, its lamp 1.8 above its top: the bounds' centre (1, 1.9, 1) is
    // inside the box, the lamp sees the open sky.
    SceneBuilder outside = inverted_box(3.8f);
    const auto floor = outside.material(Vec3::Constant(0.5f), Vec3::Zero());
    outside.quad({-2, 0, -2}, {-2, 0, 4}, {4, 0, 4}, {4, 0, -2}, floor);  // faces +y
    const lcts::KdTree outside_tree(outside.scene.geometry,
                                    lcts::KdBuildParams::standard());
    EXPECT_FALSE(lights_enclosed(outside.scene, outside_tree));
}

TEST(TwoSided, TwoSidedSurfacesLightTheOutwardBoxWithEveryOracle) {
    SceneBuilder sb = inverted_box();
    for (lcts::Material& m : sb.scene.materials) m.two_sided = true;
    const lcts::KdTree tree(sb.scene.geometry, lcts::KdBuildParams::standard());
    for (const auto& [method, name] : lcts::kVisibilityMethodNames) {
        SCOPED_TRACE(std::string(name));
        SolverParams p = quick_params();
        p.visibility = method;
        const Solution sol = solve(sb.scene, p, &tree);
        // One patch per side; the light emits from both.
        EXPECT_EQ(sol.patches.size(), 14u);
        EXPECT_NEAR(sol.stats.emitted, 2.0 * 4.0 * 0.16, 1e-5);
        // Closed: what is emitted is absorbed (the box's insides and the
        // light's two sides see each other).
        EXPECT_LT(std::abs(sol.stats.escaped), 0.02 * sol.stats.emitted);
        EXPECT_GT(sol.stats.absorbed, 0.98 * sol.stats.emitted);
        // Each wall's inner side (the back) is lit, its outer side not.
        for (std::uint32_t i = 0; i < 12; i += 2) {
            EXPECT_EQ(sol.elements[i].radiosity.maxCoeff(), 0.0f) << "outer side " << i;
            EXPECT_GT(sol.elements[i + 1].radiosity.maxCoeff(), 0.02f) << "inner side " << i;
        }
        EXPECT_TRUE(orientation_warnings(sb.scene, sol, tree).empty());
    }
}

// A thin panel in an inward box lit from one side: one two-sided primitive,
// or two one-sided ones facing apart (an offset pair when `gap` > 0, back to
// back at the same place when 0).
SceneBuilder panel_scene(bool two_sided_panel, float gap) {
    SceneBuilder sb;
    const auto wall = sb.material(Vec3::Constant(0.5f), Vec3::Zero());
    const auto lamp = sb.material(Vec3::Constant(0.3f), Vec3(4, 4, 4));
    const auto panel = sb.material(Vec3::Constant(0.7f), Vec3::Zero());
    sb.box_inward(Vec3::Zero(), Vec3(2, 2, 2), wall);
    sb.scene.prim_material[0] = lamp;  // the −x wall emits towards +x
    // The panel in the plane x = 1 facing −x (towards the light) ...
    auto at = [](float x) {
        return std::array<Vec3, 4>{Vec3(x, 0.5f, 0.5f), Vec3(x, 0.5f, 1.5f),
                                   Vec3(x, 1.5f, 1.5f), Vec3(x, 1.5f, 0.5f)};
    };
    const auto f = at(1.0f), k = at(1.0f + gap);
    sb.quad(f[0], f[1], f[2], f[3], panel);
    if (two_sided_panel)
        sb.scene.materials[panel].two_sided = true;
    else
        sb.quad(k[3], k[2], k[1], k[0], panel);  // ... and its back, facing +x
    return sb;
}

// The two sides of a two-sided panel are one primitive: neither shadows the
// other's links (their segments start on the shared plane). It matches two
// one-sided panels 1 mm apart, side by side, and two one-sided panels back to
// back at the same place (the two faces of a thin panel, which the loaders
// keep), whose links ignore their ends' twins (before, about 18 % of the
// emitted power was lost there), for every oracle.
TEST(TwoSided, TwoSidedPanelMatchesAnOffsetAndABackToBackPair) {
    const SceneBuilder one = panel_scene(true, 0.0f);
    const lcts::KdTree tree_one(one.scene.geometry, lcts::KdBuildParams::standard());
    for (const float gap : {1e-3f, 0.0f}) {
        const SceneBuilder pair = panel_scene(false, gap);
        const lcts::KdTree tree_pair(pair.scene.geometry, lcts::KdBuildParams::standard());
        for (const auto& [method, name] : lcts::kVisibilityMethodNames) {
            SCOPED_TRACE(std::string(name) + ", gap " + std::to_string(gap));
            SolverParams p = quick_params();
            p.visibility = method;
            const Solution s1 = solve(one.scene, p, &tree_one);
            const Solution s2 = solve(pair.scene, p, &tree_pair);
            ASSERT_EQ(s1.patches.size(), 8u);
            ASSERT_EQ(s2.patches.size(), 8u);
            EXPECT_EQ(s1.patches[6].prim, s1.patches[7].prim);
            EXPECT_EQ(s2.patches[6].twin, gap > 0.0f ? lcts::kNoPrimitive : s2.patches[7].prim);
            EXPECT_EQ(s2.patches[7].twin, gap > 0.0f ? lcts::kNoPrimitive : s2.patches[6].prim);
            for (std::uint32_t side = 6; side < 8; ++side) {
                const Vec3 b1 = s1.elements[side].radiosity, b2 = s2.elements[side].radiosity;
                EXPECT_GT(b1.x(), 0.0f) << side;
                EXPECT_NEAR(b1.x(), b2.x(), 0.02f * b2.x()) << "side " << side;
            }
            // The lit side is much brighter than the other.
            EXPECT_GT(s1.elements[6].radiosity.x(), 2.0f * s1.elements[7].radiosity.x());
            EXPECT_LT(std::abs(s1.stats.escaped), 0.02 * s1.stats.emitted);
            EXPECT_LT(std::abs(s2.stats.escaped), 0.02 * s2.stats.emitted);
        }
    }
}

}  // namespace
}  // namespace radiosity
