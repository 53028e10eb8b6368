#pragma once
// The visibility oracle's work and time, gathered per thread and summed
// between parallel phases.

#include <tbb/combinable.h>

#include "lcts/visibility/oracle.h"

namespace radiosity {

class OracleTally {
  public:
    /// This thread's counters, to pass to VisibilityOracle::query.
    lcts::OracleCounters& counters_here() const { return m_counters.local(); }
    /// Adds `seconds` spent in the oracle on this thread.
    void add_seconds(double seconds) const { m_seconds.local() += seconds; }

    /// The counters summed over threads (call between parallel phases).
    lcts::OracleCounters counters() const {
        lcts::OracleCounters sum;
        m_counters.combine_each([&](const lcts::OracleCounters& c) { sum += c; });
        return sum;
    }
    /// Seconds spent in the oracle, summed over threads.
    double seconds() const {
        double sum = 0.0;
        m_seconds.combine_each([&](double s) { sum += s; });
        return sum;
    }

  private:
    mutable tbb::combinable<lcts::OracleCounters> m_counters;
    mutable tbb::combinable<double> m_seconds;
};

}  // namespace radiosity
