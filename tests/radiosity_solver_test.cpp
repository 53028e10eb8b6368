// Hierarchical radiosity on closed and open boxes: form-factor sums, furnace,
// reciprocity, energy balance, oracle agreement and thread-count independence.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>

#include "lcts/geometry/polygon.h"
#include "lcts/scene/load.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/vtp_writer.h"
#include "radiosity_test_util.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using test::SceneBuilder;

SolverParams cube_params() {
    SolverParams p;
    p.eps = 1e-5;
    p.min_area = 1e-5;
    p.rays = 4;  // a convex room: nothing occludes
    p.tolerance = 1e-6;
    return p;
}

TEST(RadiositySolver, UnitCubeFormFactorsSumToOne) {
    SceneBuilder sb;
    const auto m = sb.material(Vec3::Zero(), Vec3::Ones());
    sb.box_inward(Vec3::Zero(), Vec3::Ones(), m);
    const Solution sol = solve(sb.scene, cube_params());
    for (std::uint32_t i = 0; i < 6; ++i) {
        double sum = 0.0;
        for (std::uint32_t j = 0; j < 6; ++j) sum += test::patch_form_factor(sol, i, j);
        EXPECT_NEAR(sum, 1.0, 0.005)
            << "face " << i << ", " << sol.stats.leaves << " leaves";
        // Opposite faces: the parallel closed form.
        const std::uint32_t opposite = i ^ 1u;
        EXPECT_NEAR(test::patch_form_factor(sol, i, opposite), test::ff_parallel(1, 1),
                    0.005 * test::ff_parallel(1, 1))
            << "face " << i;
    }
}

Solution furnace(const Vec3& e, float rho, const SolverParams& p) {
    SceneBuilder sb;
    const auto m = sb.material(Vec3::Constant(rho), e);
    sb.box_inward(Vec3::Zero(), Vec3(1.0f, 2.0f, 1.5f), m);
    return solve(sb.scene, p);
}

// Per patch (area average) and per leaf: B = E/(1−ρ). BF refinement alone
// bounds per-patch error only: a link at an ancestor passes its area-averaged
// transport to every descendant, and BF·A bounds the power a link misplaces,
// not the radiosity of one small descendant (with eps = min area = 1e-5 the
// worst leaf, in a corner, is 37% high: its ancestors' links sum to ΣF = 1.53,
// its hemisphere to 1.00). Hence the 5% per-leaf bound here; the receiver
// variation criterion below gives 0.5% on every leaf.
TEST(RadiositySolver, FurnaceConvergesToEmissionOverOneMinusRho) {
    const float rho = 0.5f;
    const Vec3 e(1.0f, 2.0f, 0.5f);
    SolverParams p = cube_params();
    p.min_area = 1e-3;
    const Solution sol = furnace(e, rho, p);
    const Vec3 expect = e / (1.0f - rho);
    for (std::uint32_t i = 0; i < sol.patches.size(); ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(sol.elements[i].radiosity[c], expect[c], 0.005 * expect[c])
                << "patch " << i << " channel " << c;
    for (std::uint32_t id : sol.leaves())
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(sol.elements[id].radiosity[c], expect[c], 0.05 * expect[c])
                << "element " << id << " channel " << c;
    // Energy: closed scene, everything emitted is absorbed (escaped is emitted
    // minus absorbed by definition; radiosity_energy_test checks both against
    // closed forms).
    const SolveStats& st = sol.stats;
    EXPECT_LT(std::abs(st.escaped), 0.01 * st.emitted);
}

// The specification's furnace: every leaf within 0.5%, with the receiver
// variation criterion (the receiver points' form-factor range; measured:
// worst of 196 608 leaves 0.47%, a 0.008 × 0.016 leaf whose links'
// form-factor estimates sum to 0.991 where 4096 points per link give 1.000).
// The radiosity is uniform, so the source criterion has nothing to refine.
TEST(RadiositySolver, FurnaceEveryLeafWithinHalfAPercent) {
    const float rho = 0.5f;
    const Vec3 e(1.0f, 2.0f, 0.5f);
    SolverParams p = cube_params();
    p.receiver_variation = 3e-4;
    const Solution sol = furnace(e, rho, p);
    const Vec3 expect = e / (1.0f - rho);
    for (std::uint32_t id : sol.leaves())
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(sol.elements[id].radiosity[c], expect[c], 0.005 * expect[c])
                << "element " << id << " channel " << c;
}

TEST(RadiositySolver, ReciprocityOfPerpendicularRectangles) {
    SceneBuilder sb;
    const auto m = sb.material(Vec3::Zero(), Vec3::Ones());
    sb.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, m);  // 1×1 floor
    sb.quad({0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 0}, m);  // 1×2 wall
    const Solution sol = solve(sb.scene, cube_params());
    const double a01 = sol.patches[0].area * test::patch_form_factor(sol, 0, 1);
    const double a10 = sol.patches[1].area * test::patch_form_factor(sol, 1, 0);
    EXPECT_NEAR(a01, a10, 0.01 * a01);
    EXPECT_NEAR(test::patch_form_factor(sol, 0, 1), test::ff_perpendicular(1, 2),
                0.005 * test::ff_perpendicular(1, 2));
}

TEST(RadiositySolver, EnergyBalanceInAnOpenScene) {
    // An open box (no lid) with a reflecting floor and walls and an emitting
    // square above the floor facing down.
    SceneBuilder sb;
    const auto wall = sb.material(Vec3(0.7f, 0.5f, 0.3f), Vec3::Zero());
    const auto lamp = sb.material(Vec3::Constant(0.2f), Vec3(5, 4, 3));
    sb.box_inward(Vec3::Zero(), Vec3(1, 1, 1), wall);
    sb.scene.geometry = lcts::Geometry();  // rebuild without the +y lid
    sb.scene.prim_material.clear();
    sb.scene.prim_line.clear();
    sb.quad({0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}, wall);
    sb.quad({1, 0, 0}, {1, 0, 1}, {1, 1, 1}, {1, 1, 0}, wall);
    sb.quad({0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}, wall);
    sb.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, wall);
    sb.quad({0.3f, 0.8f, 0.3f}, {0.7f, 0.8f, 0.3f}, {0.7f, 0.8f, 0.7f},
            {0.3f, 0.8f, 0.7f}, lamp);
    SolverParams p;
    p.eps = 1e-4;
    p.tolerance = 1e-6;
    const Solution sol = solve(sb.scene, p);
    const SolveStats& st = sol.stats;
    EXPECT_GT(st.escaped, 0.05 * st.emitted) << "emitted " << st.emitted << " absorbed "
                                             << st.absorbed << " escaped " << st.escaped;
}

// A small light seen by the floor only through a small hole in a black screen:
// the floor-to-light link's samples all miss the hole, yet the floor must get
// the light that passes (a link is not judged dark by its samples alone). The
// expected power is integrated directly: a segment from floor point f (y = 0)
// to light point l (y = 1) passes iff its midpoint lies in the hole.
TEST(RadiositySolver, LightThroughASmallHoleIsNotLost) {
    SceneBuilder sb;
    const auto black = sb.material(Vec3::Zero(), Vec3::Zero());
    const auto lamp = sb.material(Vec3::Zero(), Vec3::Ones());
    const std::uint32_t floor =
        sb.quad({0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}, black);  // faces +y
    const float l0 = 0.45f, l1 = 0.55f, h0 = 0.48f, h1 = 0.52f;
    sb.quad({l0, 1, l0}, {l1, 1, l0}, {l1, 1, l1}, {l0, 1, l1}, lamp);  // faces −y
    // The screen at y = 0.5: four black quads around the hole [h0, h1]².
    auto screen = [&](float x0, float x1, float z0, float z1) {
        sb.quad({x0, 0.5f, z0}, {x0, 0.5f, z1}, {x1, 0.5f, z1}, {x1, 0.5f, z0}, black);
    };
    screen(-0.5f, h0, -0.5f, 1.5f);
    screen(h1, 1.5f, -0.5f, 1.5f);
    screen(h0, h1, -0.5f, h0);
    screen(h0, h1, h1, 1.5f);
    SolverParams p;
    p.tolerance = 1e-6;
    const Solution sol = solve(sb.scene, p);
    double received = 0.0;
    for (std::uint32_t id : sol.leaves())
        if (sol.elements[id].patch == floor)
            received += sol.elements[id].area * sol.elements[id].irradiance[0];

    // Only floor points in [0.4, 0.6]² can see the light through the hole.
    constexpr int kFloor = 200, kLight = 10;
    double expected = 0.0;
    for (int i = 0; i < kFloor; ++i)
        for (int j = 0; j < kFloor; ++j) {
            const double fx = 0.4 + 0.2 * (i + 0.5) / kFloor;
            const double fz = 0.4 + 0.2 * (j + 0.5) / kFloor;
            for (int a = 0; a < kLight; ++a)
                for (int b = 0; b < kLight; ++b) {
                    const double lx = l0 + (l1 - l0) * (a + 0.5) / kLight;
                    const double lz = l0 + (l1 - l0) * (b + 0.5) / kLight;
                    const double mx = 0.5 * (fx + lx), mz = 0.5 * (fz + lz);
                    if (mx < h0 || mx > h1 || mz < h0 || mz > h1) continue;
                    const double r2 = (fx - lx) * (fx - lx) + 1.0 + (fz - lz) * (fz - lz);
                    expected += 1.0 / (std::numbers::pi * r2 * r2);  // cos·cos/(π r²)
                }
        }
    expected *=
        (0.2 / kFloor) * (0.2 / kFloor) * ((l1 - l0) / kLight) * ((l1 - l0) / kLight);
    ASSERT_GT(expected, 0.0);
    EXPECT_NEAR(received, expected, 0.1 * expected)
        << sol.stats.leaves << " leaves, " << sol.stats.links << " links";
}

lcts::Scene cornell() {
    return lcts::load_scene(std::filesystem::path(LCTS_SOURCE_DIR) / "scenes" /
                            "cornell-box.obj");
}

SolverParams cornell_params() {
    SolverParams p;
    p.eps = 2e-4;
    p.min_area = 1e-4;
    return p;
}

std::string read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RadiositySolver, KdAndEmbreeVisibilityAgree) {
    const lcts::Scene scene = cornell();
    SolverParams p = cornell_params();
    const Solution kd = solve(scene, p);
    p.visibility = lcts::VisibilityMethod::Embree;
    const Solution em = solve(scene, p);
    ASSERT_EQ(kd.patches.size(), em.patches.size());
    for (std::size_t i = 0; i < kd.patches.size(); ++i) {
        const Vec3& a = kd.elements[i].radiosity;
        const Vec3& b = em.elements[i].radiosity;
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(a[c], b[c], 1e-3 * std::max(a[c], 1e-6f))
                << "patch " << i << " channel " << c;
    }
}

TEST(RadiositySolver, ThreadCountDoesNotChangeTheVtp) {
    const lcts::Scene scene = cornell();
    const auto dir = std::filesystem::temp_directory_path() /
                     ("radiosity_threads_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::string bytes[2];
    for (int t = 1; t <= 2; ++t) {
        SolverParams p = cornell_params();
        p.threads = t;
        const Solution sol = solve(scene, p);
        const auto path = dir / ("t" + std::to_string(t) + ".vtp");
        write_vtp(path, scene, sol, build_leaf_mesh(sol));
        bytes[t - 1] = read_bytes(path);
    }
    std::filesystem::remove_all(dir);
    ASSERT_FALSE(bytes[0].empty());
    EXPECT_TRUE(bytes[0] == bytes[1]) << "the .vtp of 1 and 2 threads differ";
}

TEST(RadiositySolver, RejectsBadMaterialsWithFileAndLine) {
    SceneBuilder sb;
    const auto bad = sb.material(Vec3(0.5f, 1.0f, 0.5f), Vec3::Zero());
    sb.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, bad);
    try {
        solve(sb.scene, SolverParams{});
        FAIL() << "reflectance 1 was accepted";
    } catch (const lcts::InputError& e) {
        EXPECT_EQ(e.line(), 1);
        EXPECT_NE(std::string(e.what()).find("test-scene:1"), std::string::npos);
    }
    SceneBuilder neg;
    const auto m = neg.material(Vec3::Constant(0.5f), Vec3(1, -1, 1));
    neg.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, m);
    EXPECT_THROW(solve(neg.scene, SolverParams{}), lcts::InputError);
}

TEST(RadiositySolver, ConcaveAndConvexPolygonsBecomeConvexPatches) {
    SceneBuilder sb;
    const auto m = sb.material(Vec3::Constant(0.5f), Vec3::Zero());
    // An L-shaped hexagon (concave) and a convex hexagon.
    const std::vector<Vec3> l{{0, 0, 0}, {2, 0, 0}, {2, 1, 0},
                              {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    const std::vector<Vec3> hex{{3, 0, 0}, {4, 0, 0}, {4.5f, 1, 0},
                                {4, 2, 0}, {3, 2, 0}, {2.5f, 1, 0}};
    for (const auto* poly : {&l, &hex}) {
        sb.scene.geometry.add_polygon(*poly);
        sb.scene.prim_material.push_back(m);
        sb.scene.prim_line.push_back(1);
    }
    const std::vector<InputPatch> patches = make_patches(sb.scene);
    double area[2] = {0, 0};
    for (const InputPatch& p : patches) {
        area[p.prim] += p.area;
        EXPECT_TRUE(lcts::is_convex_polygon(std::span<const Vec3>(p.v.data(), p.count),
                                            p.normal.cast<double>(), 1e-9));
        EXPECT_GT(p.normal.z(), 0.99f);
    }
    EXPECT_NEAR(area[0], 3.0, 1e-5);
    EXPECT_NEAR(area[1], 3.0, 1e-5);
}

}  // namespace
}  // namespace radiosity
