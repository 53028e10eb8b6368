// Lit SPD scenes for the solver: all polygons kept, one light above the scene.
#include <gtest/gtest.h>

#include <filesystem>

#include "lcts/scene/load.h"
#include "scenes/lit/lit_spd.h"

namespace lcts {
namespace {

TEST(LitSpd, PolygonsKeptAndOneLightAbove) {
    const auto dir = std::filesystem::temp_directory_path() / "lcts_lit_spd_test";
    for (const auto& [scene, size, polygons] :
         {std::tuple{spd::SpdScene::Tetra, 2, 16},
          std::tuple{spd::SpdScene::Mount, 2, 32},
          std::tuple{spd::SpdScene::Gears, 1, 147}}) {
        const auto path = dir / (std::string(spd::spd_name(scene)) + ".obj");
        scenes::write_lit_spd(scene, size, path);
        const Scene lit = load_scene(path);
        ASSERT_EQ(lit.primitive_count(), static_cast<std::uint32_t>(polygons + 1))
            << spd::spd_name(scene);
        std::uint32_t light = kNoPrimitive;
        for (std::uint32_t p = 0; p < lit.primitive_count(); ++p)
            if (lit.material_of(p).emission.maxCoeff() > 0) {
                EXPECT_EQ(light, kNoPrimitive) << "more than one emitter";
                light = p;
            }
        ASSERT_NE(light, kNoPrimitive);
        // The light faces the rest of the scene: every other polygon's centre
        // lies in front of its plane.
        const Polygon& lp = lit.geometry.polygon(light);
        for (std::uint32_t p = 0; p < lit.primitive_count(); ++p) {
            if (p == light) continue;
            EXPECT_GT(lp.normal.dot(lit.geometry.bounds(p).center()) - lp.d, 0.0f);
        }
        ASSERT_TRUE(lit.camera.has_value());
    }
}

TEST(LitSpd, SceneWithoutPolygonsIsRefused) {
    EXPECT_THROW(
        scenes::write_lit_spd(spd::SpdScene::Lattice, 1,
                              std::filesystem::temp_directory_path() / "lattice.obj"),
        InputError);
}

}  // namespace
}  // namespace lcts
