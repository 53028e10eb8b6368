#pragma once
// Running the built `radiosity` binary, or any command, from a test.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace lcts::test {

struct RunResult {
    int status = -1;     ///< exit status (-1: did not exit normally)
    std::string output;  ///< stdout and stderr together
};

/// Runs the shell command `cmd` and collects its stdout and stderr.
inline RunResult run_command(const std::string& cmd) {
    RunResult r;
    FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buf;
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0)
        r.output.append(buf.data(), n);
    const int raw = ::pclose(pipe);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return r;
}

/// The built build/bin/radiosity, shell-quoted.
inline std::string radiosity_binary() {
    return std::string("'") + LCTS_BINARY_DIR + "/bin/radiosity'";
}

/// Runs build/bin/radiosity with `args` (already shell-quoted where needed).
inline RunResult run_radiosity(const std::string& args) {
    return run_command(radiosity_binary() + " " + args);
}

}  // namespace lcts::test
