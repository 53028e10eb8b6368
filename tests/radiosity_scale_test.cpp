// Scale invariance: the solver's tolerances are relative to the scene (area,
// length, power), so the Cornell box in kilometres, millimetres or metres
// refines alike and gives the same radiosity.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "lcts/scene/load.h"
#include "radiosity/solver.h"

namespace radiosity {
namespace {

namespace fs = std::filesystem;

// The Cornell box with every vertex multiplied by `scale`, loaded from a
// scaled copy of scenes/cornell-box.obj (its MTL beside it).
lcts::Scene scaled_cornell(double scale, const fs::path& dir) {
    const fs::path src = fs::path(LCTS_SOURCE_DIR) / "scenes";
    fs::create_directories(dir);
    fs::copy_file(src / "cornell-box.mtl", dir / "cornell-box.mtl",
                  fs::copy_options::overwrite_existing);
    std::ifstream in(src / "cornell-box.obj");
    std::ostringstream out;
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("v ", 0) == 0) {
            std::istringstream words(line.substr(2));
            double x, y, z;
            words >> x >> y >> z;
            char text[128];
            std::snprintf(text, sizeof text, "v %.9g %.9g %.9g", x * scale, y * scale,
                          z * scale);
            line = text;
        } else if (line.rfind("# camera", 0) == 0) {
            continue;  // a camera is not needed, and it would not be scaled
        }
        out << line << '\n';
    }
    const fs::path obj = dir / "cornell-box.obj";
    std::ofstream(obj) << out.str();
    return lcts::load_scene(obj);
}

TEST(ScaleInvariance, CornellBoxInThreeUnitsRefinesAndSolvesAlike) {
    const fs::path dir =
        fs::temp_directory_path() / ("lcts-scale-test-" + std::to_string(::getpid()));
    SolverParams p;  // the defaults of `radiosity solve`
    const double scales[] = {1.0, 1e-3, 1e3};
    Solution sols[3];
    for (int i = 0; i < 3; ++i) {
        const lcts::Scene scene = scaled_cornell(scales[i], dir / std::to_string(i));
        sols[i] = solve(scene, p);
    }
    fs::remove_all(dir);
    const std::vector<std::uint32_t> leaves = sols[0].leaves();
    ASSERT_GT(leaves.size(), 1000u);
    for (int i = 1; i < 3; ++i) {
        SCOPED_TRACE("scale " + std::to_string(scales[i]));
        ASSERT_EQ(sols[i].leaves(), leaves) << "the refinement differs";
        EXPECT_EQ(sols[i].stats.links, sols[0].stats.links);
        double worst = 0.0;
        for (std::uint32_t id : leaves) {
            const lcts::Vec3& a = sols[0].elements[id].radiosity;
            const lcts::Vec3& b = sols[i].elements[id].radiosity;
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(double(a[c]) - b[c]) /
                                            std::max(1e-6, std::abs(double(a[c]))));
        }
        EXPECT_LT(worst, 1e-5) << "largest relative radiosity difference";
        EXPECT_NEAR(sols[i].stats.escaped / sols[i].stats.emitted,
                    sols[0].stats.escaped / sols[0].stats.emitted, 1e-6);
    }
}

}  // namespace
}  // namespace radiosity
