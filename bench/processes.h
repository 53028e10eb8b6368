#pragma once
// What the benchmark drivers that run `radiosity` as child processes share:
// running a command, reading the files it wrote, naming the CPU.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace lcts::bench {

/// Runs `command` through the shell; a non-zero status is reported on stderr
/// and returned.
inline int run(const std::string& command) {
    const int rc = std::system(command.c_str());
    if (rc != 0) std::cerr << "command failed (" << rc << "): " << command << "\n";
    return rc;
}

/// The whole file at `path` ("" when it cannot be read).
inline std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The CPU's model name from /proc/cpuinfo, "unknown" without it.
inline std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

}  // namespace lcts::bench
