// `mpirun -np 2 radiosity viewfactors` writes files identical to one process.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd, std::string& output) {
    FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
    if (!pipe) return -1;
    std::array<char, 4096> buf;
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0)
        output.append(buf.data(), n);
    const int raw = ::pclose(pipe);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::string read(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// A room with a hanging cube (blocked pairs, so rays are cast and refined).
const char* kRoom = R"(v 0 0 0
v 4 0 0
v 4 3 0
v 0 3 0
v 0 0 2.5
v 4 0 2.5
v 4 3 2.5
v 0 3 2.5
v 1.5 1 0.5
v 2.5 1 0.5
v 2.5 2 0.5
v 1.5 2 0.5
v 1.5 1 1.5
v 2.5 1 1.5
v 2.5 2 1.5
v 1.5 2 1.5
o floor
f 1 2 3 4
o ceiling
f 5 8 7 6
o south
f 1 5 6 2
o north
f 4 3 7 8
o west
f 1 4 8 5
o east
f 2 6 7 3
o cube
f 13 14 15 16
f 9 12 11 10
f 9 10 14 13
f 12 16 15 11
f 9 13 16 12
f 10 11 15 14
)";

TEST(ViewFactorMpi, TwoRanksWriteTheSameFiles) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "Open MPI under AddressSanitizer reports its own leaks; skipped";
#endif
    std::string where;
    if (run("command -v mpirun", where) != 0)
        GTEST_SKIP() << "mpirun not found (install libopenmpi-dev); skipped";
    const fs::path dir =
        fs::temp_directory_path() / ("lcts_vf_mpi_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    {
        std::ofstream f(dir / "room.obj");
        f << kRoom;
    }
    const std::string bin = std::string("'") + LCTS_BINARY_DIR + "/bin/radiosity'";
    const std::string scene = "'" + (dir / "room.obj").string() + "'";
    auto outputs = [&](const char* stem) {
        std::string s;
        for (const char* ext : {".csv", ".mtx", ".txt"})
            s += " -o '" + (dir / (std::string(stem) + ext)).string() + "'";
        return s;
    };
    std::string out1, out2;
    ASSERT_EQ(run(bin + " viewfactors " + scene + outputs("one") + " --threads 1", out1),
              0)
        << out1;
    ASSERT_EQ(run("mpirun -np 2 --oversubscribe --allow-run-as-root " + bin +
                      " viewfactors " + scene + outputs("two") + " --threads 1",
                  out2),
              0)
        << out2;
    EXPECT_NE(out2.find("rows shared over 2 MPI ranks"), std::string::npos)
        << "the binary was built without MPI:\n"
        << out2;
    for (const char* ext : {".csv", ".mtx", ".txt"}) {
        const std::string a = read(dir / (std::string("one") + ext));
        EXPECT_FALSE(a.empty());
        EXPECT_EQ(a, read(dir / (std::string("two") + ext))) << ext;
    }
    fs::remove_all(dir);
}

}  // namespace
