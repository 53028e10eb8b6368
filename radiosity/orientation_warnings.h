#pragma once
// Warnings that a solution went dark because surfaces face the wrong way (the
// front of a polygon is the side its vertices run counter-clockwise about).

#include <string>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/scene.h"
#include "radiosity/solver.h"

namespace radiosity {

/// The scene is closed when each of 1000 rays from the centre of its bounding
/// box, spread evenly over the sphere of directions, hits a primitive (from
/// either side). `tree` is the kd-tree over scene.geometry.
bool scene_is_closed(const lcts::Scene& scene, const lcts::KdTree& tree);

/// One line per fault found, empty when none:
/// - more than half the emitted power escapes a closed scene;
/// - primitives that receive nothing (on either side) while the scene's
///   lights all lie behind them (lcts::Facing::Away), when together they make
///   at least 1% of the patch area.
std::vector<std::string> orientation_warnings(const lcts::Scene& scene,
                                              const Solution& sol,
                                              const lcts::KdTree& tree);

}  // namespace radiosity
