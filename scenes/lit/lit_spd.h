#pragma once
// Radiosity versions of the polygonal SPD scenes: the scene's polygons and
// patches as OBJ faces with their NFF colours as reflectance, plus an area
// light above the scene (spheres and cones are dropped: they are no patches).

#include <filesystem>

#include "scenes/spd/spd.h"

namespace lcts::scenes {

/// Writes SPD scene `scene` at size factor `size` as `obj_path` plus a sibling
/// `.mtl`, atomically. Polygons keep their vertex loops (the solver splits
/// concave ones into convex patches); the light is a downward-facing square of
/// half the scene's horizontal extent, a fifth of the extent above its top;
/// the NFF camera is kept. Throws std::invalid_argument for a size out of
/// range and lcts::InputError for a scene without polygons (lattice, balls,
/// rings, tree).
void write_lit_spd(spd::SpdScene scene, int size, const std::filesystem::path& obj_path);

}  // namespace lcts::scenes
