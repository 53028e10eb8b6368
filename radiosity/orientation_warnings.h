#pragma once
// Warnings that a solution went dark because surfaces face the wrong way (the
// front of a polygon is the side its vertices run counter-clockwise about).

#include <string>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/scene.h"
#include "radiosity/solver.h"

namespace radiosity {

/// The scene's surfaces enclose its lights when every ray from a light
/// (lcts::light_positions, at most 64), about 1000 in all spread evenly over
/// the sphere of directions, hits a primitive (from either side) past the
/// light's own surface. `tree` is the kd-tree over scene.geometry.
bool lights_enclosed(const lcts::Scene& scene, const lcts::KdTree& tree);

/// One line per fault found, empty when none:
/// - more than half the emitted power escapes although surfaces enclose
///   the lights;
/// - primitives that receive nothing (on either side) while the scene's
///   lights all lie behind them (lcts::Facing::Away), when together they make
///   at least 1% of the patch area.
std::vector<std::string> orientation_warnings(const lcts::Scene& scene,
                                              const Solution& sol,
                                              const lcts::KdTree& tree);

}  // namespace radiosity
