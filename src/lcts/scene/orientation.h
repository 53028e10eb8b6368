#pragma once
// Which way the scene's surfaces face its lights: a check of the front-side
// convention (counter-clockwise vertex order seen from the front).

#include <vector>

#include "lcts/scene/scene.h"

namespace lcts {

/// How a planar primitive's front faces the lights.
enum class Facing {
    Towards,  ///< some light lies in front of its plane
    Away,     ///< lights lie only behind its plane
    Neither,  ///< no light off its plane, or not planar (sphere, cone)
    Light,    ///< it emits itself
};

/// Per primitive, how it faces the scene's lights (light_positions, at most
/// 256). A light is in front
/// (behind) when it lies more than 1e-6 of the scene's bounding-box diagonal
/// on the normal's (the other) side of the plane.
std::vector<Facing> facing_lights(const Scene& scene);

/// The scene's point lights and the centroids of its emitting triangles and
/// polygons, in that order; at most `at_most` of them, evenly chosen.
std::vector<Vec3d> light_positions(const Scene& scene, std::size_t at_most);

/// True when the primitive is a triangle, polygon or patch whose material
/// emits (some channel > 0).
bool is_emitter(const Scene& scene, std::uint32_t prim);

}  // namespace lcts
