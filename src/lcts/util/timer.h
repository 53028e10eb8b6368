#pragma once
// Wall-clock timing of a phase.

#include <chrono>

namespace lcts {

/// Measures wall-clock seconds from construction or the last restart().
class Stopwatch {
  public:
    Stopwatch() : m_start(Clock::now()) {}

    /// Seconds since construction or the last restart().
    double seconds() const {
        return std::chrono::duration<double>(Clock::now() - m_start).count();
    }
    /// Starts again from now.
    void restart() { m_start = Clock::now(); }

  private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point m_start;
};

}  // namespace lcts
