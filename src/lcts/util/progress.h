#pragma once
// Progress of long work on stderr: a redrawn bar on a terminal, plain lines
// every few seconds otherwise (logs stay readable); silent when disabled
// (--quiet). The first report comes at once, so a run never starts silently.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

namespace lcts {

class Progress {
  public:
    /// `total` units of work titled `title`; reports only when `enabled`.
    Progress(std::string title, std::uint64_t total, bool enabled);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// Marks `n` more units done; thread-safe. Redraws a terminal bar at most
    /// ~10 times a second, writes a plain line at most every 5 seconds.
    void advance(std::uint64_t n = 1);
    /// Completes the report and ends the line (also done by the destructor).
    void done();

  private:
    void draw(std::uint64_t done_units);

    std::string m_title;
    std::uint64_t m_total;
    bool m_enabled;
    bool m_terminal;
    bool m_finished = false;
    std::atomic<std::uint64_t> m_done{0};
    std::atomic<std::int64_t> m_last_draw_ms{0};
    std::chrono::steady_clock::time_point m_start;
};

}  // namespace lcts
