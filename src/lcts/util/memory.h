#pragma once
// Memory for budgets: what the machine (and the process's control group)
// has available, sizes as users write them, and sizes for messages.

#include <cstdint>
#include <string>

namespace lcts {

/// Bytes available to new allocations now: MemAvailable of /proc/meminfo
/// (else the physical memory from sysconf), less when the process's control
/// group has a lower memory limit left; 0 when unknown.
std::uint64_t available_memory_bytes();

/// The default memory budget of one run: half of available_memory_bytes(),
/// else 2 GiB.
std::uint64_t default_memory_budget();

/// Parses a memory size: a positive number of bytes with an optional suffix
/// K, M, G or T (powers of 1024, optionally followed by "B" or "iB"), e.g.
/// "512M", "2G", "1.5GiB", "100000". Throws std::invalid_argument (one line).
std::uint64_t parse_memory_size(const std::string& text);

/// A byte count for a message: "512 B", "3.2 MB", "4.83 GB" (powers of 1024).
std::string readable_bytes(std::uint64_t bytes);

}  // namespace lcts
