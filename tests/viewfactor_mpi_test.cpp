// `mpirun -np 2 radiosity viewfactors` writes files identical to one process.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.h"

namespace {

namespace fs = std::filesystem;
using lcts::test::radiosity_binary;
using lcts::test::run_command;

std::string read(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

TEST(ViewFactorMpi, TwoRanksWriteTheSameFiles) {
    if (run_command("command -v mpirun").status != 0)
        GTEST_SKIP() << "mpirun not found (install libopenmpi-dev); skipped";
    const fs::path dir =
        fs::temp_directory_path() / ("lcts_vf_mpi_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // A room with a hanging cube: blocked pairs, so rays are cast and refined.
    const std::string scene =
        std::string("'") + LCTS_SOURCE_DIR + "/tests/data/hanging_cube_room.obj'";
    auto outputs = [&](const char* stem) {
        std::string s;
        for (const char* ext : {".csv", ".mtx", ".txt"})
            s += " -o '" + (dir / (std::string(stem) + ext)).string() + "'";
        return s;
    };
    const lcts::test::RunResult one = run_command(
        radiosity_binary() + " viewfactors " + scene + outputs("one") + " --threads 1");
    ASSERT_EQ(one.status, 0) << one.output;
    // Open MPI never frees some of its own allocations: under the sanitizers
    // the ranks run without leak detection (every other check stays on).
    const lcts::test::RunResult two =
        run_command("ASAN_OPTIONS=detect_leaks=0 mpirun -np 2 --oversubscribe --allow-run-as-root " +
                    radiosity_binary() + " viewfactors " + scene + outputs("two") +
                    " --threads 1");
    ASSERT_EQ(two.status, 0) << two.output;
    EXPECT_NE(two.output.find("rows shared over 2 MPI ranks"), std::string::npos)
        << "the binary was built without MPI:\n"
        << two.output;
    for (const char* ext : {".csv", ".mtx", ".txt"}) {
        const std::string a = read(dir / (std::string("one") + ext));
        EXPECT_FALSE(a.empty());
        EXPECT_EQ(a, read(dir / (std::string("two") + ext))) << ext;
    }
    fs::remove_all(dir);
}

}  // namespace
