#pragma once
// The solver's parallel loop over owned items.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstddef>

namespace radiosity {

/// Runs body(i) for i in [0, n) in parallel; body may write only data owned by
/// i, so results do not depend on scheduling.
template <class F>
void parallel_each(std::size_t n, const F& body) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                      });
}

}  // namespace radiosity
