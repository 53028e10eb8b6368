#pragma once
// Transport over the links: a Jacobi gather, push–pull through the element
// quadtree (Hanrahan et al. 1991 §4), and the energy balance of a solution.

#include "radiosity/solver.h"

namespace radiosity {

/// One iteration: every element gathers irradiance over its links from the
/// previous iteration's radiosity, then each patch's quadtree pushes it down
/// (leaves: B = E + ρ·H) and pulls area-averaged B up. Returns the largest
/// relative change of a leaf's radiosity channel, changes below `floor`
/// counting relative to `floor`.
double gather_and_push_pull(Solution& sol, double floor);

/// Fills the power figures of sol.stats (emitted, absorbed, escaped; see
/// SolveStats) with the current radiosity; runs one more iteration.
void compute_energy(Solution& sol, double floor);

}  // namespace radiosity
