#pragma once
// The one place a thread count is applied: a TBB arena of that many threads.

#include <tbb/task_arena.h>

#include <utility>

namespace lcts {

/// Runs `body()` in a TBB arena of `threads` worker threads (0: all hardware
/// threads) and returns its result; parallel loops inside it use at most that
/// many threads.
template <class Body>
decltype(auto) with_threads(int threads, Body&& body) {
    tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
    return arena.execute(std::forward<Body>(body));
}

/// The worker threads available to parallel loops started here.
inline int current_threads() {
    return tbb::this_task_arena::max_concurrency();
}

}  // namespace lcts
