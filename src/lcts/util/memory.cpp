#include "lcts/util/memory.h"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "lcts/util/numbers.h"

namespace lcts {
namespace {

/// The first number in `file`, or 0 when unreadable (or "max").
std::uint64_t number_in(const char* file) {
    std::ifstream in(file);
    unsigned long long v = 0;
    return in >> v ? v : 0;
}

/// Memory the process's control group may still take: its limit less its
/// usage; 0 when there is no limit (or it cannot be read).
std::uint64_t cgroup_memory_left() {
    std::uint64_t limit = number_in("/sys/fs/cgroup/memory.max");
    std::uint64_t used = number_in("/sys/fs/cgroup/memory.current");
    if (limit == 0) {
        limit = number_in("/sys/fs/cgroup/memory/memory.limit_in_bytes");
        used = number_in("/sys/fs/cgroup/memory/memory.usage_in_bytes");
    }
    if (limit == 0 || limit >= (1ull << 60)) return 0;  // none ("max" or huge)
    return limit > used ? limit - used : 1;
}

}  // namespace

std::uint64_t available_memory_bytes() {
    std::uint64_t available = 0;
    std::ifstream meminfo("/proc/meminfo");
    std::string line;
    while (std::getline(meminfo, line)) {
        unsigned long long kb = 0;
        if (std::sscanf(line.c_str(), "MemAvailable: %llu kB", &kb) == 1 && kb > 0) {
            available = kb * 1024ull;
            break;
        }
    }
    if (available == 0) {
        const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
        if (pages > 0 && page > 0)
            available =
                static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
    }
    // A memory limit of the process's control group (v2, else v1) may be lower
    if (const auto limit = cgroup_memory_left(); limit > 0 && limit < available)
        available = limit;
    return available;
}

std::uint64_t default_memory_budget() {
    const std::uint64_t available = available_memory_bytes();
    return available > 0 ? available / 2 : 2ull << 30;
}

std::uint64_t parse_memory_size(const std::string& text) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double x = std::strtod(begin, &end);
    std::string suffix = end != nullptr ? std::string(end) : std::string();
    double scale = 1.0;
    if (!suffix.empty()) {
        const std::string units = "KMGT";
        const auto u = units.find(static_cast<char>(std::toupper(suffix[0])));
        if (u != std::string::npos) {
            scale = std::pow(1024.0, static_cast<double>(u + 1));
            suffix.erase(0, 1);
        }
        if (suffix == "iB" || suffix == "B" || suffix == "b") suffix.clear();
    }
    const double bytes = x * scale;
    if (text.empty() || end == begin || !suffix.empty() || !std::isfinite(bytes) ||
        !(bytes >= 1.0) || bytes > 1.8e19)
        throw std::invalid_argument(
            "expected a positive memory size such as 512M or 2G, got " +
            quoted_text(text));
    return static_cast<std::uint64_t>(bytes);
}

std::string readable_bytes(std::uint64_t bytes) {
    static const char* const units[] = {"B", "KB", "MB", "GB", "TB", "PB", "EB"};
    double v = static_cast<double>(bytes);
    int u = 0;
    while (v >= 1024.0 && u < 6) {
        v /= 1024.0;
        ++u;
    }
    char buf[32];
    if (u == 0)
        std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(bytes));
    else
        std::snprintf(buf, sizeof buf, "%.3g %s", v, units[u]);
    return buf;
}

}  // namespace lcts
