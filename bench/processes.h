#pragma once
// What the benchmark drivers that run `radiosity` as child processes share:
// their command line, running a command, reading the files it wrote, naming
// the CPU.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <string>

namespace lcts::bench {

/// A driver's command line: --radiosity BIN, --out DIR (the results folder),
/// --work DIR (its scratch folder) and its own flags without a value.
struct DriverArgs {
    std::filesystem::path radiosity = "build/bin/radiosity", out = "docs/results", work;
    std::set<std::string> flags;  ///< the flags given, without "--"
    bool has(const std::string& flag) const { return flags.count(flag) > 0; }
};

/// Parses `argv` of driver `name` whose scratch folder defaults to `work` and
/// which knows `flags`; on anything else prints the usage and returns nullopt.
inline std::optional<DriverArgs> parse_driver_args(
    int argc, char** argv, const std::string& name, std::filesystem::path work,
    std::initializer_list<std::string> flags) {
    DriverArgs args;
    args.work = std::move(work);
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool value = i + 1 < argc;
        if (a == "--radiosity" && value) {
            args.radiosity = argv[++i];
        } else if (a == "--out" && value) {
            args.out = argv[++i];
        } else if (a == "--work" && value) {
            args.work = argv[++i];
        } else if (a.rfind("--", 0) == 0 &&
                   std::count(flags.begin(), flags.end(), a.substr(2))) {
            args.flags.insert(a.substr(2));
        } else {
            std::cerr << "usage: " << name
                      << " [--radiosity BIN] [--out DIR] [--work DIR]";
            for (const std::string& f : flags) std::cerr << " [--" << f << "]";
            std::cerr << "\n";
            return std::nullopt;
        }
    }
    return args;
}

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
