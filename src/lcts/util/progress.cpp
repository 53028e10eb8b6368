#include "lcts/util/progress.h"

#include <unistd.h>

#include <cstdio>
#include <mutex>

namespace lcts {
namespace {

std::mutex g_draw_mutex;

constexpr std::int64_t kTerminalPeriodMs = 100;
constexpr std::int64_t kLinePeriodMs = 5000;

}  // namespace

Progress::Progress(std::string title, std::uint64_t total, bool enabled)
    : m_title(std::move(title)),
      m_total(total),
      m_enabled(enabled),
      m_terminal(::isatty(::fileno(stderr)) != 0),
      m_start(std::chrono::steady_clock::now()) {
    if (m_enabled) draw(0);
}

Progress::~Progress() {
    done();
}

void Progress::advance(std::uint64_t n) {
    const std::uint64_t now_done = m_done.fetch_add(n, std::memory_order_relaxed) + n;
    if (!m_enabled) return;
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                        std::chrono::steady_clock::now() - m_start)
                        .count();
    std::int64_t last = m_last_draw_ms.load(std::memory_order_relaxed);
    if (ms - last < (m_terminal ? kTerminalPeriodMs : kLinePeriodMs)) return;
    if (!m_last_draw_ms.compare_exchange_strong(last, ms)) return;
    draw(now_done);
}

void Progress::done() {
    if (!m_enabled || m_finished) return;
    m_finished = true;
    draw(m_total);
    if (m_terminal) std::fputc('\n', stderr);
}

void Progress::draw(std::uint64_t done_units) {
    std::lock_guard lock(g_draw_mutex);
    const double frac =
        m_total ? std::min(1.0, double(done_units) / double(m_total)) : 1.0;
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    const int percent = int(frac * 100.0 + 0.5);
    if (!m_terminal) {
        std::fprintf(stderr, "%s: %d%% after %.1f s\n", m_title.c_str(), percent, secs);
        return;
    }
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth);
    std::fprintf(stderr, "\r%-12s [%.*s%*s] %3d%% %6.1fs", m_title.c_str(), filled,
                 "##############################", kWidth - filled, "", percent, secs);
    std::fflush(stderr);
}

}  // namespace lcts
