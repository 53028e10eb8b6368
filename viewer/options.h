#pragma once
// Checking radiosity-view's numeric options before anything starts: finite
// numbers in range with readable messages, and the memory a screenshot of a
// given size needs against a budget. Plain C++ without VTK.

#include <cstdint>
#include <string>

namespace lcts::view {

/// `x` for a message: at most 6 significant digits ("0.2", "1e+300",
/// "1.79769e+308"), never hundreds of digits.
std::string readable_number(double x);

/// A byte count for a message: "512 B", "3.2 MB", "4.83 GB" (powers of 1024).
std::string readable_bytes(std::uint64_t bytes);

/// Which end of a range is allowed.
enum class Bound { inclusive, exclusive };

/// Parses the whole of `text` as a finite number in [lo, hi] (the low end
/// excluded with Bound::exclusive). Throws std::invalid_argument with one
/// line otherwise: "expected a finite number, got 'nan'", "1e+300 is outside
/// [0.2, 10]", or with hi the largest double "0 is not above 0" (numbers as
/// readable_number() prints them).
double parse_finite(const std::string& text, double lo, double hi,
                    Bound low = Bound::inclusive);

/// Parses a memory size: a positive number of bytes with an optional suffix
/// K, M, G or T (powers of 1024, optionally followed by "B" or "iB"), e.g.
/// "512M", "2G", "1.5GiB", "100000". Throws std::invalid_argument (one line).
std::uint64_t parse_memory_size(const std::string& text);

/// Estimated peak memory of an offscreen screenshot of width × height pixels
/// rendered with `samples` multisamples: the multisampled colour and depth
/// buffers, the resolved buffers, the grabbed RGB image and the PNG
/// encoding (per pixel 8·samples + 8 + 3·3 bytes).
std::uint64_t screenshot_bytes(int width, int height, int samples);

/// The default memory budget of one run: half the memory available now
/// (MemAvailable of /proc/meminfo, else the physical memory from sysconf;
/// less when the process's control group has a lower memory limit left),
/// else 2 GiB.
std::uint64_t default_memory_budget();

}  // namespace lcts::view
