// Output files that cannot lie: staged temporaries committed together, write
// errors (a full disk) reported with the file and the OS reason and never
// replacing a good file, stale temporaries of killed runs cleaned, and bad
// output paths refused before any work.
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "lcts/scene/error.h"
#include "lcts/util/output_files.h"

namespace lcts {
namespace {

namespace fs = std::filesystem;

class OutputFilesTest : public ::testing::Test {
  protected:
    void SetUp() override {
        m_dir = fs::temp_directory_path() /
                ("lcts-output-files-" + std::to_string(::getpid()) + "-" +
                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override {
        if (m_mounted) ::umount(m_dir.c_str());
        std::error_code ec;
        fs::remove_all(m_dir, ec);
    }

    fs::path m_dir;
    bool m_mounted = false;
};

std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void put(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

// The files of a directory (temporaries are hidden, so list everything).
int entries(const fs::path& dir) {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

TEST_F(OutputFilesTest, StagedFilesAppearOnlyOnCommit) {
    const fs::path a = m_dir / "a.txt", b = m_dir / "sub" / "b.txt";
    put(a, "old a");
    {
        OutputFiles out;
        out.stage(a, "new a");
        out.stage(b, "new b");
        EXPECT_EQ(read(a), "old a") << "staging must not touch the target";
        EXPECT_FALSE(fs::exists(b));
        out.commit();
    }
    EXPECT_EQ(read(a), "new a");
    EXPECT_EQ(read(b), "new b");
    EXPECT_EQ(entries(m_dir), 2) << "a temporary was left behind";
    EXPECT_EQ(entries(m_dir / "sub"), 1);
}

TEST_F(OutputFilesTest, AnUncommittedSetLeavesEveryTargetAndNoTemporary) {
    const fs::path a = m_dir / "a.vtp";
    put(a, "good");
    {
        OutputFiles out;
        out.stage(a, "replacement");
        // A later output fails: its directory is a regular file.
        put(m_dir / "file", "x");
        EXPECT_THROW(out.stage(m_dir / "file" / "b.png", "b"), std::runtime_error);
    }
    EXPECT_EQ(read(a), "good");
    EXPECT_EQ(entries(m_dir), 2);  // a.vtp and file
}

// A full disk: a small tmpfs (needs root; skipped otherwise). The old file
// stays as it was, the message names the file and the reason, nothing is left.
TEST_F(OutputFilesTest, AFullDiskNeverReplacesAGoodFile) {
    if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
    if (::mount("tmpfs", m_dir.c_str(), "tmpfs", 0, "size=100k") != 0)
        GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
    m_mounted = true;
    const fs::path target = m_dir / "solution.vtp";
    const std::string good(20'000, 'g');
    write_file_atomically(target, good);
    ASSERT_EQ(read(target), good);
    const std::string big(170'000, 'b');  // more than the disk holds
    try {
        write_file_atomically(target, big);
        FAIL() << "a write to a full disk succeeded";
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(target.string()), std::string::npos) << what;
        EXPECT_NE(what.find("No space left"), std::string::npos) << what;
    }
    EXPECT_EQ(read(target), good) << "the good file was replaced";
    EXPECT_EQ(entries(m_dir), 1) << "a temporary was left on the full disk";
    // A set of two whose second file does not fit leaves the first alone too.
    const fs::path other = m_dir / "stats.json";
    put(other, "{}");
    {
        OutputFiles out;
        out.stage(other, "{\"new\": 1}");
        EXPECT_THROW(out.stage(target, big), std::runtime_error);
    }
    EXPECT_EQ(read(other), "{}");
    EXPECT_EQ(read(target), good);
    EXPECT_EQ(entries(m_dir), 2);
}

// A run killed while writing leaves the target old or new, never partial; its
// temporary is removed by the next run's path check in that directory.
TEST_F(OutputFilesTest, AKilledWriterLeavesNoHalfFileAndItsTemporaryIsCleaned) {
    const fs::path target = m_dir / "big.bin";
    const std::string old_text = "the old contents";
    put(target, old_text);
    const std::string big(16u << 20, 'n');
    for (int delay_us : {0, 2000, 20000}) {
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            for (;;) write_file_atomically(target, big);
        }
        ::usleep(static_cast<useconds_t>(delay_us));
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        const std::string now = read(target);
        EXPECT_TRUE(now == old_text || now == big)
            << "after " << delay_us << " us: a target of " << now.size() << " bytes";
    }
    // Whatever the child left behind is a temporary of a dead process.
    check_output_paths({{"-o", target}}, {});
    EXPECT_EQ(entries(m_dir), 1) << "a dead run's temporary was not removed";
}

TEST_F(OutputFilesTest, ATemporaryOfALiveRunIsKept) {
    // This process is alive: its own temporary name must survive the check.
    const fs::path mine = m_dir / (".out.tmp" + std::to_string(::getppid()) + "_0.vtp");
    put(mine, "in progress");
    check_output_paths({{"-o", m_dir / "out.vtp"}}, {});
    EXPECT_TRUE(fs::exists(mine));
}

TEST_F(OutputFilesTest, BadOutputPathsAreRefusedUpFront) {
    const fs::path scene = m_dir / "scene.obj";
    put(scene, "v 0 0 0\n");
    auto refused = [&](const std::vector<OutputPath>& outputs, const std::string& part) {
        try {
            check_output_paths(outputs, {scene});
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
            return true;
        }
        return false;
    };
    EXPECT_TRUE(refused({{"-o", ""}}, "empty"));
    EXPECT_TRUE(refused({{"-o", scene}}, "overwrite an input"));
    EXPECT_TRUE(refused({{"-o", m_dir / "sub" / ".." / "scene.obj"}}, "overwrite"));
    EXPECT_TRUE(refused({{"-o", m_dir / "x.vtp"}, {"--image", m_dir / "x.vtp"}},
                        "same file as -o"));
    EXPECT_TRUE(refused({{"-o", m_dir}}, "directory"));
    put(m_dir / "plain", "x");
    EXPECT_TRUE(refused({{"-o", m_dir / "plain" / "x.vtp"}}, "output directory"));
    EXPECT_FALSE(
        refused({{"-o", m_dir / "new" / "x.vtp"}, {"--stats", m_dir / "x.json"}}, ""));
    EXPECT_TRUE(fs::is_directory(m_dir / "new")) << "the output directory is made";
}

}  // namespace
}  // namespace lcts
