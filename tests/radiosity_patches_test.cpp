// Input patches where solids rest on a surface: the covered part of the
// surface is cut away (exact areas from the footprints' own vertices), and
// nothing else is cut.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "lcts/scene/load.h"
#include "radiosity/patches.h"
#include "radiosity_test_util.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using test::SceneBuilder;

double area_of_prim(const std::vector<InputPatch>& patches, std::uint32_t prim) {
    double sum = 0.0;
    for (const InputPatch& p : patches)
        if (p.prim == prim) sum += p.area;
    return sum;
}

// Area of a loop of points in the y = const plane (shoelace in x, z).
double xz_area(const std::vector<Vec3>& v) {
    double s = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const Vec3& a = v[i];
        const Vec3& b = v[(i + 1) % v.size()];
        s += a.z() * b.x() - a.x() * b.z();
    }
    return 0.5 * std::abs(s);
}

// A box without a bottom face standing at height `y` over the rotated
// footprint `f` (counter-clockwise seen from above), faces outward.
void add_open_box(SceneBuilder& sb, const std::vector<Vec3>& f, float y, float h,
                  std::uint32_t mat) {
    const Vec3 up(0, h, 0), at(0, y, 0);
    const std::size_t n = f.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 a = f[i] + at, b = f[(i + 1) % n] + at;
        sb.quad(a, b, b + up, a + up, mat);
    }
    std::vector<Vec3> top;
    for (const Vec3& p : f) top.push_back(p + at + up);
    sb.scene.geometry.add_polygon(top);
    sb.scene.prim_material.push_back(mat);
    sb.scene.prim_line.push_back(0);
}

// Counter-clockwise seen from +y: decreasing angle in (x, z).
std::vector<Vec3> rotated_square(float cx, float cz, float r, float angle) {
    std::vector<Vec3> out;
    for (int k = 0; k < 4; ++k) {
        const float a = angle - k * 1.5707963f;
        out.emplace_back(cx + r * std::cos(a), 0.0f, cz + r * std::sin(a));
    }
    return out;
}

TEST(Patches, FloorLosesWhatABoxStandingOnItCovers) {
    SceneBuilder sb;
    const auto m = sb.material(Vec3::Constant(0.5f), Vec3::Zero());
    // Two floor quads side by side (facing +y); the box straddles their seam.
    const std::uint32_t left = sb.quad({0, 0, 0}, {0, 0, 2}, {1, 0, 2}, {1, 0, 0}, m);
    const std::uint32_t right = sb.quad({1, 0, 0}, {1, 0, 2}, {2, 0, 2}, {2, 0, 0}, m);
    const std::vector<Vec3> f = rotated_square(0.9f, 1.0f, 0.3f, 0.4f);
    add_open_box(sb, f, 0.0f, 0.5f, m);
    const std::vector<InputPatch> patches = make_patches(sb.scene);
    const double covered = xz_area(f);
    EXPECT_NEAR(area_of_prim(patches, left) + area_of_prim(patches, right), 4.0 - covered,
                1e-5);
    // Both floor quads are cut; no floor piece reaches under the box.
    EXPECT_LT(area_of_prim(patches, left), 2.0 - 1e-3);
    EXPECT_LT(area_of_prim(patches, right), 2.0 - 1e-3);
    for (const InputPatch& p : patches) {
        if (p.prim != left && p.prim != right) continue;
        Vec3 c = Vec3::Zero();
        for (int i = 0; i < p.count; ++i) c += p.v[i];
        c /= static_cast<float>(p.count);
        EXPECT_GT((c - Vec3(0.9f, 0.0f, 1.0f)).norm(), 0.3f * 0.7f)
            << "a floor piece's centre lies under the box";
    }
    // The box's own faces are whole: 4 sides of 0.5 · side, the top.
    const double side = std::sqrt(covered);
    for (std::uint32_t q = right + 1; q < right + 5; ++q)
        EXPECT_NEAR(area_of_prim(patches, q), 0.5 * side, 1e-5);
    EXPECT_NEAR(area_of_prim(patches, right + 5), covered, 1e-5);
}

TEST(Patches, NothingIsCutWithoutContact) {
    SceneBuilder sb;
    const auto m = sb.material(Vec3::Constant(0.5f), Vec3::Zero());
    // A closed room: its walls stand on its floor, but around free space.
    sb.box_inward(Vec3::Zero(), Vec3(2, 2, 2), m);
    // A box floating 1 cm above the floor.
    add_open_box(sb, rotated_square(1.0f, 1.0f, 0.3f, 0.2f), 0.01f, 0.5f, m);
    const std::vector<InputPatch> patches = make_patches(sb.scene);
    ASSERT_EQ(patches.size(), sb.scene.geometry.size());
    for (std::uint32_t q = 0; q < 6; ++q) EXPECT_NEAR(area_of_prim(patches, q), 4.0, 1e-6);
}

TEST(Patches, CornellFloorLosesTheBlocksFootprints) {
    const lcts::Scene scene = lcts::load_scene(std::filesystem::path(LCTS_SOURCE_DIR) /
                                               "scenes" / "cornell-box.obj");
    const std::vector<InputPatch> patches = make_patches(scene);
    // The floor is primitive 0; the blocks' footprints are the bottom corners
    // of their faces (scenes/cornell-box.obj).
    const std::vector<Vec3> floor{{552.8f, 0, 0}, {0, 0, 0}, {0, 0, 559.2f},
                                  {549.6f, 0, 559.2f}};
    const std::vector<Vec3> short_block{{130, 0, 65}, {82, 0, 225}, {240, 0, 272},
                                        {290, 0, 114}};
    const std::vector<Vec3> tall_block{{423, 0, 247}, {265, 0, 296}, {314, 0, 456},
                                       {472, 0, 406}};
    const double expected = xz_area(floor) - xz_area(short_block) - xz_area(tall_block);
    EXPECT_NEAR(area_of_prim(patches, 0), expected, 1e-6 * expected);
    // Every other primitive keeps its area.
    const lcts::Geometry& g = scene.geometry;
    for (std::uint32_t q = 1; q < g.size(); ++q) {
        std::vector<Vec3> loop;
        if (g.type(q) == lcts::PrimType::Triangle) {
            const lcts::Triangle& t = g.triangle(q);
            loop = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        } else {
            const std::span<const Vec3> v = g.polygon_vertices(q);
            loop.assign(v.begin(), v.end());
        }
        const double whole = 0.5 * lcts::newell_normal(loop).norm();
        EXPECT_NEAR(area_of_prim(patches, q), whole, 1e-6 * whole) << "primitive " << q;
    }
}

}  // namespace
}  // namespace radiosity
