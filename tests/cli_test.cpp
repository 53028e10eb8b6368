// The `radiosity` binary's `info`, `render`, `solve`, `scene` and `spd` on good and
// bad input: exit status, messages, and no output file left behind (or
// clobbered) on failure.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "temp_dir_test.h"
#include "test_util.h"

namespace lcts {
namespace {

namespace fs = std::filesystem;

using test::RunResult;
RunResult run(const std::string& args) {
    return test::run_radiosity(args);
}

std::string quote(const fs::path& p) {
    return "'" + p.string() + "'";
}

class Cli : public lcts::test::TempDirTest {
  protected:
    void SetUp() override {
        TempDirTest::SetUp();
        ASSERT_TRUE(fs::exists(fs::path(LCTS_BINARY_DIR) / "bin" / "radiosity"))
            << "build the radiosity binary first";
    }
};

// Two spheres, a quad, a concave hexagon, a patch, a cylinder and a cone.
const char* kSmallNff = R"(v
from 0 -6 1
at 0 0 0.5
up 0 0 1
angle 40
hither 0.1
resolution 32 32
b 0.1 0.2 0.3
f 0.8 0.8 0.8 1 0 0 0 1
p 4
-2 -2 0
2 -2 0
2 2 0
-2 2 0
s 0 0 1 0.5
s 1 0 1 0.25
p 6
1.5 0 0
1.5 1 0
1.5 1 0.5
1.5 0.5 0.5
1.5 0.5 1
1.5 0 1
pp 3
-1 -1 0.1 0 0 1
-0.5 -1 0.1 0 0 1
-0.5 -0.5 0.1 0.1 0 1
c 1 1 0 0.2 1 1 1 0.2
c 1 -1 0 0.3 1 -1 0.5 0
)";

TEST_F(Cli, InfoJsonCountsPrimitivesByType) {
    const fs::path scene = write("small.nff", kSmallNff);
    const RunResult r = run("info --json " + quote(scene));
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["primitives"]["sphere"], 2);
    EXPECT_EQ(j["primitives"]["polygon"], 2);
    EXPECT_EQ(j["primitives"]["patch"], 1);
    EXPECT_EQ(j["primitives"]["cylinder"], 1);
    EXPECT_EQ(j["primitives"]["cone"], 1);
    EXPECT_EQ(j["primitives"]["triangle"], 0);
    EXPECT_EQ(j["total"], 7);
    for (const char* key : {"nodes", "leaves", "empty_leaves", "max_depth", "sah_cost",
                            "bytes", "build_seconds"})
        EXPECT_TRUE(j["kd"].contains(key)) << key;
    EXPECT_GE(j["kd"]["leaves"].get<int>(), 1);
    EXPECT_EQ(j["kd"]["preset"], "default");
    const RunResult paper = run("info --json --kd-preset paper " + quote(scene));
    ASSERT_EQ(paper.status, 0) << paper.output;
    EXPECT_EQ(nlohmann::json::parse(paper.output)["kd"]["preset"], "paper");
    const RunResult text = run("info " + quote(scene));
    ASSERT_EQ(text.status, 0) << text.output;
    EXPECT_NE(text.output.find("7 total"), std::string::npos) << text.output;
}

TEST_F(Cli, InfoSpdScenesHaveTheReferenceCounts) {
    LCTS_REQUIRE_SHARED();
    const RunResult r =
        run("info --json " + quote(test::shared_dir() / "data" / "spd" / "rings.nff"));
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output);
    EXPECT_EQ(j["primitives"]["sphere"], 4200);
    EXPECT_EQ(j["primitives"]["cylinder"], 4200);
    EXPECT_EQ(j["primitives"]["polygon"], 1);
    EXPECT_EQ(j["total"], 8401);
}

TEST_F(Cli, UnknownOptionsAndValuesAreErrors) {
    const fs::path scene = write("small.nff", kSmallNff);
    for (const std::string& args : std::vector<std::string>{
             "render " + quote(scene) + " --bogus", "info " + quote(scene) + " --bogus",
             "render " + quote(scene) + " --method fastest",
             "render " + quote(scene) + " --resolution 0",
             "render " + quote(scene) + " --kd-preset best",
             "render " + quote(scene) + " --camera 1,2,3",
             "solve " + quote(scene) + " --receiver-variation -1",
             "solve " + quote(scene) + " --source-variation nan",
             "solve " + quote(scene) + " --eps 0", "solve " + quote(scene) + " --eps nan",
             "solve " + quote(scene) + " --min-area inf", "render", "info"}) {
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
        EXPECT_FALSE(r.output.empty()) << args;
    }
    EXPECT_FALSE(fs::exists("out/small.png"));
}

TEST_F(Cli, MissingFileNamesThePath) {
    const fs::path missing = dir() / "no-such-scene.nff";
    const fs::path out = dir() / "out.png";
    for (const std::string cmd : {"info ", "render "}) {
        const RunResult r = run(cmd + quote(missing) + " -o " + quote(out));
        if (cmd == "info ") {  // info has no -o: retry without it
            const RunResult i = run(cmd + quote(missing));
            EXPECT_EQ(i.status, 2) << i.output;
            EXPECT_NE(i.output.find(missing.string()), std::string::npos) << i.output;
            continue;
        }
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find(missing.string()), std::string::npos) << r.output;
    }
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, MalformedNffNamesFileAndLineAndLeavesOutputsAlone) {
    // Line 12 holds a vertex with a non-number.
    std::string bad = kSmallNff;
    bad.replace(bad.find("2 -2 0\n2 2 0"), 6, "2 -2 zero");
    const fs::path scene = write("bad.nff", bad);
    const fs::path out = dir() / "new.png";
    const fs::path stats = dir() / "new.json";
    const RunResult r =
        run("render " + quote(scene) + " -o " + quote(out) + " --stats " + quote(stats));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(scene.string() + ":12"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(stats));

    // An existing output is not overwritten.
    const fs::path existing = write("existing.png", "keep me");
    const RunResult again = run("render " + quote(scene) + " -o " + quote(existing));
    EXPECT_EQ(again.status, 2) << again.output;
    std::ifstream in(existing);
    std::stringstream content;
    content << in.rdbuf();
    EXPECT_EQ(content.str(), "keep me");
    // And no temporary file is left in the folder.
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir())) ++files;
    EXPECT_EQ(files, 2);  // bad.nff and existing.png
}

TEST_F(Cli, RenderWithoutCameraIsAnError) {
    const fs::path scene = write("nocam.nff", "s 0 0 0 1\n");
    const fs::path out = dir() / "nocam.png";
    const RunResult r = run("render " + quote(scene) + " -o " + quote(out));
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("camera"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    // With --camera it works.
    const RunResult ok = run("render " + quote(scene) + " -o " + quote(out) +
                             " --camera 0,-5,0,0,0,0,0,0,1,40 --resolution 16 --quiet");
    EXPECT_EQ(ok.status, 0) << ok.output;
    EXPECT_TRUE(fs::exists(out));
}

TEST_F(Cli, RenderWritesImageAndStats) {
    const fs::path scene = write("small.nff", kSmallNff);
    for (const char* method : {"hierarchical", "rope", "brute", "embree"}) {
        const fs::path out = dir() / (std::string(method) + ".png");
        const fs::path stats = dir() / (std::string(method) + ".json");
        const RunResult r = run("render " + quote(scene) + " --method " + method +
                                " --resolution 24 --threads 2 --quiet -o " + quote(out) +
                                " --stats " + quote(stats));
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_NE(r.output.find(out.string()), std::string::npos) << r.output;
        ASSERT_TRUE(fs::exists(out));
        std::ifstream in(stats);
        const nlohmann::json j = nlohmann::json::parse(in);
        EXPECT_EQ(j["method"], method);
        EXPECT_EQ(j["rays"], 24 * 24);
        EXPECT_EQ(j["threads"], 2);
        EXPECT_GT(j["rays_hit"].get<int>(), 0);
        for (const char* key :
             {"traversal_steps_per_ray", "leaves_per_ray", "intersections_per_ray",
              "seconds_ray_shooting", "kd_leaves", "kd_build_seconds"})
            EXPECT_TRUE(j.contains(key)) << key;
    }
}

std::string file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// --links records the oracle's per-link details during the solve; the
// solution file must not change by a byte, and the links file must name the
// oracle and carry its arrays.
TEST_F(Cli, SolveLinksLeaveTheSolutionAlone) {
    const fs::path scene = fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj";
    for (const char* method : {"hlcts", "shaft"}) {
        SCOPED_TRACE(method);
        std::string vtp[2];
        for (int with = 0; with < 2; ++with) {
            const std::string stem = dir() / (method + std::to_string(with));
            std::string args = "solve " + quote(scene) + " --visibility " + method +
                               " --eps 1e-3 --min-area 1e-3 --quiet -o " +
                               quote(stem + ".vtp") + " --stats " +
                               quote(stem + ".json") + " --image " +
                               quote(stem + ".png") + " --resolution 16";
            if (with) args += " --links " + quote(stem + ".links.vtp");
            const RunResult r = run(args);
            ASSERT_EQ(r.status, 0) << r.output;
            vtp[with] = file_bytes(stem + ".vtp");
            if (!with) continue;
            const std::string links = file_bytes(stem + ".links.vtp");
            EXPECT_NE(r.output.find(stem + ".links.vtp"), std::string::npos) << r.output;
            for (const std::string& name :
                 {std::string("visibility_method"), std::string("oracle_first"),
                  std::string("oracle_count"),
                  std::string(method == std::string("hlcts") ? "hlcts_cells"
                                                             : "shaft_candidates")})
                EXPECT_NE(links.find("Name=\"" + name + "\""), std::string::npos) << name;
        }
        ASSERT_FALSE(vtp[0].empty());
        EXPECT_TRUE(vtp[0] == vtp[1]) << "--links changed the solution file";
    }
}

// Careless output paths are refused before the solve (exit 2, one line) and
// leave every existing file as it was; a solve that asks for some outputs
// writes only those.
TEST_F(Cli, SolveRefusesBadOutputPathsAndWritesOnlyWhatWasAskedFor) {
    const fs::path scene = write("quad.nff", kSmallNff);
    const fs::path vtp = write("old.vtp", "old solution");
    const fs::path plain = write("plain", "a file, not a directory");
    const std::string fast = " --eps 1e-2 --min-area 1e-2 --quiet";
    struct Case {
        std::string args, says;
    };
    const std::vector<Case> bad = {
        {"-o ''", "empty"},
        {"-o " + quote(scene), "overwrite an input"},
        {"-o " + quote(vtp) + " --image " + quote(vtp), "same file"},
        {"-o " + quote(vtp) + " --image " + quote(plain / "x.png"), "output directory"},
        {"-o " + quote(vtp) + " --stats " + quote(dir()), "directory"},
        {"-o " + quote(vtp) + " --max-memory ''", "memory size"},
        {"-o " + quote(vtp) + " --receiver-variation ''", "finite number"},
        {"-o " + quote(vtp) + " --eps 1e400", "finite number"},
    };
    for (const Case& c : bad) {
        SCOPED_TRACE(c.args);
        const RunResult r = run("solve " + quote(scene) + " " + c.args + fast);
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
        // One line (option errors add the hint to --help).
        EXPECT_LE(std::count(r.output.begin(), r.output.end(), '\n'), 2) << r.output;
        EXPECT_EQ(r.output.rfind("radiosity: ", 0), 0u) << r.output;
        EXPECT_EQ(file_bytes(vtp), "old solution");
        EXPECT_EQ(file_bytes(scene), kSmallNff);
    }
    // Only -o: no stats, no picture, nothing else in the folder.
    const RunResult r = run("solve " + quote(scene) + " -o " + quote(vtp) + fast);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(file_bytes(vtp), "old solution");
    int files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir())) ++files;
    EXPECT_EQ(files, 3) << "quad.nff, old.vtp and plain only";
}

// A budget too small for the scene's top-level links refuses the scene with
// the estimate; a budget that stops refinement keeps a valid, flagged solution.
TEST_F(Cli, SolveMemoryBudget) {
    const fs::path scene = fs::path(LCTS_SOURCE_DIR) / "scenes" / "cornell-box.obj";
    const fs::path vtp = dir() / "budget.vtp", json = dir() / "budget.json";
    const RunResult refused =
        run("solve " + quote(scene) + " -o " + quote(vtp) + " --max-memory 1K --quiet");
    EXPECT_EQ(refused.status, 2) << refused.output;
    EXPECT_NE(refused.output.find("top-level links"), std::string::npos)
        << refused.output;
    EXPECT_FALSE(fs::exists(vtp));
    const RunResult stopped =
        run("solve " + quote(scene) + " -o " + quote(vtp) + " --stats " + quote(json) +
            " --max-memory 2M --eps 1e-6 --quiet");
    ASSERT_EQ(stopped.status, 0) << stopped.output;
    EXPECT_NE(stopped.output.find("memory budget"), std::string::npos) << stopped.output;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_TRUE(j["budget_reached"].get<bool>());
    EXPECT_GT(j["elements"].get<int>(), 0);
}

// Typos get a suggestion on the one error line; --version prints the version.
TEST_F(Cli, TyposAreAnsweredWithTheClosestNameAndVersionPrints) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"solv", "unknown command 'solv' (did you mean 'solve'?)"},
        {"scene rom -o x.obj", "unknown command 'rom' (did you mean 'room'?)"},
        {"solve --esp 1", "(did you mean --eps?)"},
        {"render x.nff --methd embree", "(did you mean --method?)"},
        {"frobnicate", "unknown command 'frobnicate'\n"},
    };
    for (const auto& [args, says] : cases) {
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 2) << args << ": " << r.output;
        EXPECT_NE(r.output.find(says), std::string::npos) << args << ": " << r.output;
    }
    const RunResult v = run("--version");
    EXPECT_EQ(v.status, 0);
    EXPECT_EQ(v.output.rfind("radiosity ", 0), 0u) << v.output;
    EXPECT_EQ(v.output.back(), '\n');
}

// The stats say which program wrote them and how it was called.
TEST_F(Cli, SolveStatsNameTheVersionAndTheCommandLine) {
    const fs::path scene = write("small.nff", kSmallNff);
    const fs::path json = dir() / "s.json";
    const RunResult r = run("solve " + quote(scene) + " --stats " + quote(json) +
                            " --eps 1e-2 --min-area 1e-2 --quiet");
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_FALSE(j["version"].get<std::string>().empty());
    const std::string line = j["command_line"];
    EXPECT_NE(line.find("solve " + scene.string()), std::string::npos) << line;
    EXPECT_NE(line.find("--eps 1e-2"), std::string::npos) << line;
}

// Every file of a folder with its bytes.
std::map<std::string, std::string> folder(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::directory_iterator(dir))
        files[e.path().filename().string()] = file_bytes(e.path());
    return files;
}

// Bad scenes given to `solve --strict` (without it the coincident face and
// the non-planar polygon are repaired: tests/cli_input_test.cpp): exit status
// 2, one message naming the file and line, every existing output (.vtp,
// stats, picture) byte for byte as it was, and no temporary left in the
// folder.
TEST_F(Cli, SolveBadInputLeavesEveryOutputAlone) {
    const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    write("white.mtl", "newmtl white\nKd 1 1 1\n");  // reflectance 1: refused by solve
    struct Case {
        std::string file, text;
        int line;
        std::string needle;
    };
    const std::vector<Case> cases = {
        {"index.obj", tri + "f 1 2 x\n", 4, "bad vertex index 'x'"},
        {"mtllib.obj", "mtllib missing.mtl\n" + tri + "f 1 2 3\n", 1,
         "cannot open material library 'missing.mtl'"},
        {"twice.obj", tri + "f 1 2 3\nf 2 3 1\n", 5, "coincides with the face of line 4"},
        {"white.obj", "mtllib white.mtl\nusemtl white\n" + tri + "f 1 2 3\n", 6,
         "is outside [0, 1)"},
        {"bent.nff", "p 4\n0 0 0\n1 0 0\n1 1 0.5\n0 1 0\n", 1, "not planar"},
        {"index.ply",
         "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
         "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
         13, "vertex index 3 out of range"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        const fs::path scene = write(c.file, c.text);
        for (const char* out : {"out.vtp", "out.json", "out.png"}) write(out, "keep me");
        const auto before = folder(dir());
        const RunResult r =
            run("solve " + quote(scene) + " -o " + quote(dir() / "out.vtp") +
                " --stats " + quote(dir() / "out.json") + " --image " +
                quote(dir() / "out.png") + " --quiet --strict");
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find(scene.string() + ":" + std::to_string(c.line) + ": "),
                  std::string::npos)
            << r.output;
        EXPECT_NE(r.output.find(c.needle), std::string::npos) << r.output;
        EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
        EXPECT_EQ(folder(dir()), before) << "outputs changed or temporaries left";
    }
}

// Bad options of `scene` and `spd`: exit status 2, a message naming the
// option or value, existing outputs untouched and no temporary left.
TEST_F(Cli, SceneAndSpdBadInputLeaveOutputsAlone) {
    for (const char* name : {"room.obj", "room.mtl", "lit.obj", "lit.mtl", "tetra.nff"})
        write(name, "keep me");
    const auto before = folder(dir());
    const std::string room = " -o " + quote(dir() / "room.obj");
    const std::string lit = " -o " + quote(dir() / "lit.obj");
    const std::string nff = " -o " + quote(dir() / "tetra.nff");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"scene room --boxes -1" + room, "--boxes"},
        {"scene room --boxes 100001" + room, "--boxes"},
        {"scene room --boxes 3 --seed x" + room, "--seed"},
        {"scene room --boxes 3", "--output"},
        {"scene spd bogus" + lit, "bogus"},
        {"scene spd tetra --size 0" + lit, "--size"},
        {"spd bogus" + nff, "bogus"},
        {"spd tetra --size 0" + nff, "--size"},
        {"spd tetra --size 1001" + nff, "--size"},
    };
    for (const auto& [args, needle] : cases) {
        SCOPED_TRACE(args);
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 2) << r.output;
        EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
        EXPECT_EQ(folder(dir()), before) << "outputs changed or temporaries left";
    }
}

}  // namespace
}  // namespace lcts
