#pragma once
// The statistics JSON of a solve (keys documented in the README).

#include <nlohmann/json.hpp>

#include <string>

#include "lcts/scene/scene.h"
#include "radiosity/solver.h"

namespace radiosity {

/// The statistics of a solve (keys in docs/stats.md). `seconds_output` and
/// `seconds_total` are measured by the caller, `command_line` is the run's
/// command line as typed.
nlohmann::json stats_json(const lcts::Scene& scene, const Solution& sol,
                          const SolverParams& params, double seconds_output,
                          double seconds_total, const std::string& command_line);

/// Peak resident memory of this process in MB (VmHWM), 0 when unknown.
double peak_memory_mb();

}  // namespace radiosity
