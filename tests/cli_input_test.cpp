// The input side of `radiosity solve` and `info`: the built-in Cornell box from
// any folder, --light, several files, --two-sided and the orientation
// warnings, tolerant loading and --strict.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"
#include "temp_dir_test.h"
#include "test_util.h"

namespace lcts {
namespace {

namespace fs = std::filesystem;
using test::RunResult;

nlohmann::json read_json(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

// Quick solver settings for the small scenes here.
const std::string kQuick = " --eps 1e-3 --min-area 1e-3 -q";

// A 2 m box with outward normals (a modelling tool's cube) and a light quad
// inside facing down, in material `lamp`; the walls are object `walls`.
const char* kOutwardBox = R"(mtllib box.mtl
v 0 0 0
v 2 0 0
v 2 2 0
v 0 2 0
v 0 0 2
v 2 0 2
v 2 2 2
v 0 2 2
v 0.8 1.8 0.8
v 1.2 1.8 0.8
v 1.2 1.8 1.2
v 0.8 1.8 1.2
o walls
usemtl wall
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 4 8 7 3
f 1 5 8 4
f 2 3 7 6
o lamp
usemtl lamp
f 9 10 11 12
)";
const char* kBoxMtl = "newmtl wall\nKd 0.6 0.5 0.4\nnewmtl lamp\nKd 0.3 0.3 0.3\nKe 4 4 4\n";

class CliInput : public lcts::test::TempDirTest {
  protected:
    void SetUp() override {
        TempDirTest::SetUp();
        ASSERT_TRUE(fs::exists(fs::path(LCTS_BINARY_DIR) / "bin" / "radiosity"))
            << "build the radiosity binary first";
    }
    // Runs radiosity in the test's folder.
    RunResult run_here(const std::string& args) {
        return test::run_command("cd '" + dir().string() + "' && " +
                                 test::radiosity_binary() + " " + args);
    }
};

TEST_F(CliInput, BareSolveUsesTheBuiltInCornellBoxFromAnyFolder) {
    const RunResult r = run_here("solve --eps 1e-2 -q");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* ext : {".vtp", ".json", ".png"})
        EXPECT_TRUE(fs::exists(dir() / "out" / (std::string("cornell-box") + ext))) << ext;
    const nlohmann::json j = read_json(dir() / "out" / "cornell-box.json");
    EXPECT_EQ(j["scene"], "cornell-box");
    EXPECT_TRUE(j["warnings"].empty()) << j["warnings"];
    EXPECT_GT(j["energy"]["absorbed"].get<double>(), 0.0);
    EXPECT_EQ(j["repairs"]["degenerate_faces"], 0);
}

TEST_F(CliInput, OutwardBoxWarnsAndTwoSidedLightsIt) {
    write("box.mtl", kBoxMtl);
    const fs::path box = write("box.obj", kOutwardBox);
    const RunResult dark = run_here("solve box.obj --stats dark.json" + kQuick);
    ASSERT_EQ(dark.status, 0) << dark.output;
    EXPECT_NE(dark.output.find("warning: 100% of the emitted power escapes although "
                               "surfaces enclose the lights"),
              std::string::npos)
        << dark.output;
    EXPECT_NE(dark.output.find("6 surfaces"), std::string::npos) << dark.output;
    const nlohmann::json d = read_json(dir() / "dark.json");
    EXPECT_EQ(d["warnings"].size(), 2u);
    EXPECT_NEAR(d["energy"]["escaped"].get<double>(), d["energy"]["emitted"].get<double>(),
                1e-6);

    const RunResult lit = run_here("solve box.obj --two-sided --stats lit.json" + kQuick);
    ASSERT_EQ(lit.status, 0) << lit.output;
    EXPECT_EQ(lit.output.find("warning"), std::string::npos) << lit.output;
    const nlohmann::json l = read_json(dir() / "lit.json");
    EXPECT_TRUE(l["warnings"].empty());
    EXPECT_GT(l["energy"]["absorbed"].get<double>(),
              0.95 * l["energy"]["emitted"].get<double>());

    // info: the walls face away from the light.
    const RunResult info = run_here("info --json box.obj");
    ASSERT_EQ(info.status, 0) << info.output;
    const nlohmann::json i = nlohmann::json::parse(info.output);
    EXPECT_EQ(i["lights"], 1);
    EXPECT_EQ(i["emitting_materials"], 1);
    ASSERT_EQ(i["facing"].size(), 2u);
    EXPECT_EQ(i["facing"][0]["material"], "wall");
    EXPECT_EQ(i["facing"][0]["away"], 6);
    EXPECT_EQ(i["facing"][0]["towards"], 0);
    EXPECT_EQ(i["facing"][1]["emitting"], 1);
    const RunResult text = run_here("info box.obj");
    EXPECT_NE(text.output.find("wall"), std::string::npos) << text.output;
    EXPECT_NE(text.output.find("6 away"), std::string::npos) << text.output;
}

TEST_F(CliInput, LightByNameAndSeveralFiles) {
    // A PLY floor with no emission and an OBJ room whose walls get a light.
    write("box.mtl", kBoxMtl);
    write("box.obj", kOutwardBox);
    write("floor.ply", R"(ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 1
property list uchar int vertex_indices
end_header
0.5 0.1 0.5
0.5 0.1 1.5
1.5 0.1 1.5
1.5 0.1 0.5
)" "4 0 1 2 3\n");
    // The floor alone has no light: nothing is lit.
    const RunResult none = run_here("info --json floor.ply");
    ASSERT_EQ(none.status, 0) << none.output;
    EXPECT_EQ(nlohmann::json::parse(none.output)["lights"], 0);
    const RunResult lit =
        run_here("solve floor.ply --light default=2 --stats a.json" + kQuick);
    ASSERT_EQ(lit.status, 0) << lit.output;
    EXPECT_NEAR(read_json(dir() / "a.json")["energy"]["emitted"].get<double>(), 2.0, 1e-5);

    // Both files in one scene; the floor (facing +y) lit by the box's lamp
    // made two-sided and by --light on object `walls` (bare or prefixed name).
    const RunResult both = run_here(
        "solve box.obj floor.ply --two-sided --light walls=0,0,1 --light "
        "floor:default=0.5,0.5,0.5 --stats b.json" +
        kQuick);
    ASSERT_EQ(both.status, 0) << both.output;
    const nlohmann::json b = read_json(dir() / "b.json");
    EXPECT_EQ(b["scene"], "box.obj + floor.ply");
    bool floor_seen = false;
    for (const auto& p : b["patches"])
        if (p["material"] == "floor:default") floor_seen = true;
    EXPECT_TRUE(floor_seen);
    // Emission: lamp 4·0.16 and walls 1/3 · 24 m², and the floor 0.5 · 1 m²,
    // each two-sided.
    EXPECT_NEAR(b["energy"]["emitted"].get<double>(), 2.0 * (0.64 + 8.0 + 0.5), 1e-3);
}

TEST_F(CliInput, UnknownLightNamesAndBadValuesExitTwo) {
    write("box.mtl", kBoxMtl);
    write("box.obj", kOutwardBox);
    const RunResult r = run_here("solve box.obj --light lamb=1 -o x.vtp");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("'lamb'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("did you mean 'lamp'?"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir() / "x.vtp"));
    for (const std::string spec : {"lamp", "lamp=", "lamp=1,2", "lamp=-1", "lamp=nan",
                                   "=1", "lamp=1,2,x"}) {
        const RunResult bad = run_here("solve box.obj --light '" + spec + "' -o x.vtp");
        EXPECT_EQ(bad.status, 2) << spec << "\n" << bad.output;
        EXPECT_FALSE(fs::exists(dir() / "x.vtp"));
    }
}

TEST_F(CliInput, TolerantByDefaultStrictOnRequest) {
    // A 4 m wall with one vertex 5 cm off its plane, a zero-area face and a
    // duplicate face, lit by a small quad; the material library's name has a
    // blank.
    write("my room.mtl", "newmtl lamp\nKe 5 5 5\n");
    write("room.obj", R"(mtllib my room.mtl
v 0 0 0
v 4 0 0
v 4 4 0.05
v 0 4 0
v 1 1 1
v 2 1 1
v 2 2 1
v 1 2 1
v 3 3 3
f 1 2 3 4
f 1 5 5 9
usemtl lamp
f 5 8 7 6
f 6 5 8 7
)");
    const RunResult ok = run_here("solve room.obj --stats s.json -q --eps 1e-2");
    ASSERT_EQ(ok.status, 0) << ok.output;
    EXPECT_NE(ok.output.find("warning: cut 1 non-planar face into triangles"),
              std::string::npos)
        << ok.output;
    EXPECT_NE(ok.output.find("warning: dropped 1 degenerate face"), std::string::npos)
        << ok.output;
    EXPECT_NE(ok.output.find("warning: dropped 1 duplicate face"), std::string::npos)
        << ok.output;
    EXPECT_NE(ok.output.find("warning: merged 1 duplicate vertex"), std::string::npos)
        << ok.output;
    const nlohmann::json s = read_json(dir() / "s.json");
    EXPECT_EQ(s["repairs"]["nonplanar_faces"], 1);
    EXPECT_EQ(s["repairs"]["degenerate_faces"], 1);
    EXPECT_EQ(s["repairs"]["duplicate_faces"], 1);
    EXPECT_EQ(s["repairs"]["merged_vertices"], 1);
    EXPECT_EQ(s["warnings"].size(), 4u);

    const RunResult strict = run_here("solve room.obj --strict -q -o x.vtp");
    EXPECT_EQ(strict.status, 2) << strict.output;
    EXPECT_NE(strict.output.find("room.obj:11: polygon is not planar"), std::string::npos)
        << strict.output;
    EXPECT_EQ(std::count(strict.output.begin(), strict.output.end(), '\n'), 1)
        << strict.output;
    EXPECT_FALSE(fs::exists(dir() / "x.vtp"));
    const RunResult info = run_here("info room.obj --strict");
    EXPECT_EQ(info.status, 2) << info.output;
    EXPECT_NE(info.output.find("room.obj:11:"), std::string::npos) << info.output;
}

}  // namespace
}  // namespace lcts
