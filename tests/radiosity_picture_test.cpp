// The solution's pictures: the OpenEXR file read back with OpenEXR holds the
// linear radiance B/π of the solution (not clamped, no exposure), and the PNG
// is the same picture under the shared exposure rule.
#include <gtest/gtest.h>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cli_run.h"
#include "lcts/scene/load.h"
#include "lcts/util/output_files.h"
#include "radiosity/exr_image.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/picture.h"

namespace radiosity {
namespace {

namespace fs = std::filesystem;
using lcts::Vec3;

// The R, G, B channels of an OpenEXR file as an image.
lcts::Image read_exr(const fs::path& path) {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i win = file.header().dataWindow();
    const int w = win.max.x - win.min.x + 1, h = win.max.y - win.min.y + 1;
    std::vector<float> planes(3 * static_cast<std::size_t>(w) * h);
    Imf::FrameBuffer frame;
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(file.header().channels().findChannel(names[c])) << names[c];
        EXPECT_EQ(file.header().channels().findChannel(names[c])->type, Imf::FLOAT);
        char* base =
            reinterpret_cast<char*>(&planes[c * static_cast<std::size_t>(w) * h]);
        base -= (win.min.x + static_cast<std::ptrdiff_t>(win.min.y) * w) * sizeof(float);
        frame.insert(names[c], Imf::Slice(Imf::FLOAT, base, sizeof(float),
                                          sizeof(float) * static_cast<std::size_t>(w)));
    }
    file.setFrameBuffer(frame);
    file.readPixels(win.min.y, win.max.y);
    lcts::Image img(w, h);
    const std::size_t n = img.pixels.size();
    for (std::size_t i = 0; i < n; ++i)
        img.pixels[i] = Vec3(planes[i], planes[n + i], planes[2 * n + i]);
    return img;
}

TEST(Picture, ExrHoldsTheLinearRadianceOfTheSolution) {
    const lcts::Scene scene =
        lcts::load_scene(fs::path(LCTS_SOURCE_DIR) / "scenes/cornell-box.obj");
    SolverParams p;
    p.eps = 1e-3;
    const Solution sol = solve(scene, p);
    const LeafMesh mesh = build_leaf_mesh(sol);
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    constexpr int res = 48;
    const fs::path path = fs::temp_directory_path() /
                          ("picture_test_" + std::to_string(::getpid()) + ".EXR");
    lcts::write_file_atomically(path, picture_file(path, scene, sol, mesh, tree, res));
    const lcts::Image exr = read_exr(path);
    fs::remove(path);
    ASSERT_EQ(exr.width, res);
    ASSERT_EQ(exr.height, res);

    // Pixel by pixel the radiosity picture over π, and the PNG's linear values
    // its exposed copy
    const lcts::Image b = render_radiosity(scene, sol, mesh, tree, res);
    const lcts::Image shown = render_solution(scene, sol, mesh, tree, res);
    const double exposure = solution_exposure(sol, mesh);
    const float inv_pi = static_cast<float>(1.0 / std::numbers::pi);
    for (std::size_t i = 0; i < exr.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            ASSERT_EQ(exr.pixels[i][c], b.pixels[i][c] * inv_pi) << i;
            EXPECT_NEAR(shown.pixels[i][c],
                        exposure * std::numbers::pi * exr.pixels[i][c],
                        1e-5 * shown.pixels[i][c] + 1e-7)
                << i;
        }

    // Linear and unclamped: the light's pixels are its radiosity over π, far
    // above 1, and no pixel exceeds the brightest vertex value
    float light_min = 1e30f, brightest = 0.0f;
    for (std::uint32_t id : mesh.leaves)
        if (sol.patches[sol.elements[id].patch].emission.maxCoeff() > 0.0f)
            light_min = std::min(light_min, sol.elements[id].radiosity.x());
    for (const Vec3& v : mesh.point_radiosity) brightest = std::max(brightest, v.x());
    float exr_max = 0.0f;
    for (const Vec3& v : exr.pixels) exr_max = std::max(exr_max, v.x());
    EXPECT_GT(exr_max, 1.0f);
    EXPECT_GE(exr_max, 0.999f * light_min * inv_pi);
    EXPECT_LE(exr_max, 1.00001f * brightest * inv_pi);
}

// `radiosity solve --image` picks the format by the name: OpenEXR for .exr (any
// case), PNG otherwise, and writes only what was asked for.
TEST(Picture, SolveImageFormatByName) {
    const fs::path dir =
        fs::temp_directory_path() / ("picture_cli_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string scene = std::string(LCTS_SOURCE_DIR) + "/scenes/cornell-box.obj";
    auto magic = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        std::string m(4, '\0');
        in.read(m.data(), 4);
        return m;
    };
    for (const auto& [name, expected] :
         {std::pair{"a.exr", std::string("\x76\x2f\x31\x01")},
          std::pair{"b.EXR", std::string("\x76\x2f\x31\x01")},
          std::pair{"c.png", std::string("\x89PNG")}}) {
        const fs::path out = dir / name;
        const lcts::test::RunResult r = lcts::test::run_radiosity(
            "solve '" + scene + "' --eps 1e-2 --resolution 16 --quiet --image '" +
            out.string() + "'");
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_EQ(magic(out), expected) << name;
    }
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 3);
    fs::remove_all(dir);
}

TEST(Picture, EmptyImageIsRefused) {
    EXPECT_THROW(encode_exr(lcts::Image()), std::runtime_error);
}

}  // namespace
}  // namespace radiosity
