// `radiosity viewfactors` and `radiosity exchange` end to end: outputs by
// extension, the report, and bad input (file:line, exit status 2, outputs
// untouched).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_run.h"
#include "viewfactor_closed_forms.h"

namespace {

namespace fs = std::filesystem;

using lcts::test::RunResult;
RunResult run(const std::string& args) {
    return lcts::test::run_radiosity(args);
}

std::string read(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void write(const fs::path& p, const std::string& text) {
    std::ofstream f(p, std::ios::binary);
    f << text;
}

const char* kCubeVs3 = R"(T unit cube
C encl=1 eps=1e-4
F 3
V 1 0 0 0
V 2 1 0 0
V 3 1 1 0
V 4 0 1 0
V 5 0 0 1
V 6 1 0 1
V 7 1 1 1
V 8 0 1 1
S 1 1 2 3 4 0 0 0.9 floor
S 2 5 8 7 6 0 0 0.9 ceiling
S 3 1 5 6 2 0 0 0.9 south
S 4 4 3 7 8 0 0 0.9 north
S 5 1 4 8 5 0 0 0.9 west
S 6 2 6 7 3 0 0 0.9 east
End of data
)";

class ViewFactorCli : public ::testing::Test {
  protected:
    void SetUp() override {
        ASSERT_TRUE(fs::exists(fs::path(LCTS_BINARY_DIR) / "bin" / "radiosity"))
            << "build the radiosity binary first";
        m_dir = fs::temp_directory_path() /
                ("lcts_vf_cli_" + std::to_string(::getpid()) + "_" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override { fs::remove_all(m_dir); }
    std::string path(const std::string& name) const {
        return "'" + (m_dir / name).string() + "'";
    }
    fs::path m_dir;
};

TEST_F(ViewFactorCli, Vs3CubeToEveryFormat) {
    write(m_dir / "cube.vs3", kCubeVs3);
    const RunResult r =
        run("viewfactors " + path("cube.vs3") + " -o " + path("f.csv") + " -o " +
            path("f.json") + " -o " + path("f.mtx") + " -o " + path("f.txt"));
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string csv = read(m_dir / "f.csv");
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "surface,floor,ceiling,south,north,west,east");
    const nlohmann::json j = nlohmann::json::parse(read(m_dir / "f.json"));
    ASSERT_EQ(j["surfaces"].size(), 6u);
    EXPECT_EQ(j["surfaces"][0]["name"], "floor");
    EXPECT_NEAR(j["surfaces"][0]["area"].get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(j["F"][0][1].get<double>(), lcts::test::parallel_rectangles(1, 1, 1),
                1e-8);
    EXPECT_NEAR(j["F"][0][2].get<double>(), lcts::test::perpendicular_rectangles(1, 1, 1),
                1e-8);
    const auto& rep = j["report"];
    EXPECT_EQ(rep["enforce"], "closure");  // encl=1
    EXPECT_LT(rep["max_row_sum_error_before"].get<double>(), 1e-9);
    EXPECT_LT(rep["max_row_sum_error_after"].get<double>(), 1e-12);
    EXPECT_LT(rep["max_reciprocity_error_before"].get<double>(), 1e-9);
    EXPECT_TRUE(rep.contains("seconds"));
    EXPECT_TRUE(rep.contains("rays"));
    const std::string mtx = read(m_dir / "f.mtx");
    EXPECT_EQ(mtx.rfind("%%MatrixMarket matrix coordinate real general\n", 0), 0u);
    EXPECT_NE(mtx.find("\n6 6 30\n"), std::string::npos);
    const std::string txt = read(m_dir / "f.txt");
    EXPECT_NE(txt.find("\n1 1 1 1 1 1\n0.000000 0.199825 0.200044"), std::string::npos)
        << txt;
    EXPECT_NE(txt.find("\n0.900 0.900 0.900 0.900 0.900 0.900\n"), std::string::npos);
}

TEST_F(ViewFactorCli, ObjObjectsAndEnforcementChoice) {
    write(m_dir / "two.obj",
          "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
          "o lower\nf 1 2 3 4\no upper\nf 5 8 7 6\n");
    RunResult r = run("viewfactors " + path("two.obj") + " -o " + path("f.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    nlohmann::json j = nlohmann::json::parse(read(m_dir / "f.json"));
    EXPECT_EQ(j["surfaces"][1]["name"], "upper");
    EXPECT_EQ(j["report"]["enforce"], "none");  // not an enclosure
    EXPECT_NEAR(j["F"][0][1].get<double>(), lcts::test::parallel_rectangles(1, 1, 1),
                1e-8);
    r = run("viewfactors " + path("two.obj") + " -o " + path("g.json") +
            " --enforce reciprocity --surfaces material");
    ASSERT_EQ(r.status, 0) << r.output;
    j = nlohmann::json::parse(read(m_dir / "g.json"));
    EXPECT_EQ(j["surfaces"].size(), 1u);
    EXPECT_EQ(j["report"]["enforce"], "reciprocity");
}

TEST_F(ViewFactorCli, BadInputLeavesOutputsUntouched) {
    write(m_dir / "out.csv", "keep me\n");
    write(m_dir / "bad.vs3", "T t\nF 3\nV 1 0 0 0\nV 2 1 0 0\nS 1 1 2 7 0 0 0 0.9 a\n");
    RunResult r = run("viewfactors " + path("bad.vs3") + " -o " + path("out.csv"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("bad.vs3:5: vertex 7 is not defined"), std::string::npos)
        << r.output;
    EXPECT_EQ(read(m_dir / "out.csv"), "keep me\n");

    write(m_dir / "bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
    r = run("viewfactors " + path("bad.obj") + " -o " + path("out.csv"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("bad.obj:3:"), std::string::npos) << r.output;
    EXPECT_EQ(read(m_dir / "out.csv"), "keep me\n");

    write(m_dir / "cube.vs3", kCubeVs3);
    r = run("viewfactors " + path("cube.vs3") + " -o " + path("out.csv") + " -o " +
            path("out.xyz"));
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(read(m_dir / "out.csv"), "keep me\n");
    r = run("viewfactors " + path("cube.vs3") + " -o " + path("out.csv") +
            " --enforce always");
    EXPECT_EQ(r.status, 2);
    r = run("viewfactors " + path("missing.obj") + " -o " + path("out.csv"));
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(read(m_dir / "out.csv"), "keep me\n");
    EXPECT_FALSE(fs::exists(m_dir / "out.xyz"));
}

TEST_F(ViewFactorCli, ExchangeInTheCube) {
    write(m_dir / "cube.vs3", kCubeVs3);
    write(m_dir / "props.csv", "name,emissivity\nfloor,0.5\n");
    RunResult r = run("exchange " + path("cube.vs3") + " --temperature '*=300'" +
                      " --temperature floor=400 --properties " + path("props.csv") +
                      " -o " + path("q.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(read(m_dir / "q.json"));
    ASSERT_EQ(j["surfaces"].size(), 6u);
    EXPECT_EQ(j["surfaces"][0]["name"], "floor");
    EXPECT_EQ(j["surfaces"][0]["emissivity"], 0.5);
    EXPECT_EQ(j["surfaces"][1]["emissivity"], 0.9);
    double sum = 0.0;
    for (const auto& s : j["surfaces"]) sum += s["net_flow"].get<double>();
    const double q0 = j["surfaces"][0]["net_flow"].get<double>();
    EXPECT_GT(q0, 100.0);
    EXPECT_NEAR(sum, 0.0, 1e-9 * q0);

    write(m_dir / "q.csv", "keep me\n");
    r = run("exchange " + path("cube.vs3") + " --temperature roof=300 -o " +
            path("q.csv"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("no surface named 'roof'"), std::string::npos) << r.output;
    r = run("exchange " + path("cube.vs3") + " --temperature floor=300 -o " +
            path("q.csv"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("no temperature for surface 'ceiling'"), std::string::npos);
    write(m_dir / "bad.csv", "name,temperature\nfloor,hot\n");
    r = run("exchange " + path("cube.vs3") + " --properties " + path("bad.csv") + " -o " +
            path("q.csv"));
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.output.find("bad.csv:2: bad temperature 'hot'"), std::string::npos)
        << r.output;
    EXPECT_EQ(read(m_dir / "q.csv"), "keep me\n");
}

}  // namespace
