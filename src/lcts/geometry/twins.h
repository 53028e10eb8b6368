#pragma once
// Back-to-back twins: the two one-sided faces of a thin panel, modelled as two
// primitives at the same place facing opposite ways.

#include <cstdint>
#include <vector>

#include "lcts/geometry/primitives.h"

namespace lcts {

/// For each primitive of `g`, its back-to-back twin, or kNoPrimitive: another
/// triangle, polygon or patch with as many vertices, each within `tolerance`
/// (length) of one of its own, whose normal is opposite (dot < -0.999). Of
/// several such primitives the one of least id is taken. Spheres and cones
/// have none.
std::vector<std::uint32_t> back_to_back_twins(const Geometry& g, float tolerance);

}  // namespace lcts
