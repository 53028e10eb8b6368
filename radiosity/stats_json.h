#pragma once
// The statistics JSON of a solve (keys documented in the README).

#include <nlohmann/json.hpp>

#include <string>

#include "lcts/scene/scene.h"
#include "radiosity/solver.h"

namespace radiosity {

/// The phases of a run that the command measures around the solve.
struct RunSeconds {
    double load = 0.0;    ///< reading and repairing the scene files
    double checks = 0.0;  ///< the orientation checks after the solve
    double output = 0.0;  ///< the leaf mesh and every output file
    double total = 0.0;   ///< the whole run
};

/// The statistics of a solve (keys in docs/stats.md); `command_line` is the
/// run's command line as typed.
nlohmann::json stats_json(const lcts::Scene& scene, const Solution& sol,
                          const SolverParams& params, const RunSeconds& seconds,
                          const std::string& command_line);

/// Peak resident memory of this process in MB (VmHWM), 0 when unknown.
double peak_memory_mb();

}  // namespace radiosity
