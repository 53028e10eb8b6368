#include "viewer/options.h"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace lcts::view {
namespace {

/// The user's text for a message, shortened when long.
std::string quoted(const std::string& text) {
    if (text.size() <= 24) return "'" + text + "'";
    return "'" + text.substr(0, 20) + "...' (" + std::to_string(text.size()) +
           " characters)";
}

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

std::string readable_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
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

double parse_finite(const std::string& text, double lo, double hi, Bound low) {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(begin, &end);
    const bool parsed = !text.empty() && end != begin && *end == '\0';
    if (!parsed || !std::isfinite(x) || (errno == ERANGE && std::abs(x) > 1.0))
        throw std::invalid_argument("expected a finite number, got " + quoted(text));
    const bool low_ok = low == Bound::exclusive ? x > lo : x >= lo;
    if (low_ok && x <= hi) return x;
    if (hi >= std::numeric_limits<double>::max())  // no upper end to speak of
        throw std::invalid_argument(readable_number(x) + " is not " +
                                    (low == Bound::exclusive ? "above " : "at least ") +
                                    readable_number(lo));
    throw std::invalid_argument(readable_number(x) + " is outside " +
                                (low == Bound::exclusive ? "(" : "[") +
                                readable_number(lo) + ", " + readable_number(hi) + "]");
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
            "expected a positive memory size such as 512M or 2G, got " + quoted(text));
    return static_cast<std::uint64_t>(bytes);
}

std::uint64_t screenshot_bytes(int width, int height, int samples) {
    const std::uint64_t pixels =
        static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
    const std::uint64_t per_pixel =
        8u * static_cast<std::uint64_t>(samples > 1 ? samples : 1) + 8u + 9u;
    return pixels * per_pixel;
}

std::uint64_t default_memory_budget() {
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
    return available > 0 ? available / 2 : 2ull << 30;
}

}  // namespace lcts::view
