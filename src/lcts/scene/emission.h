#pragma once
// Lights added by name: emission set on a material, or on every primitive of
// an OBJ object or group.

#include <string>
#include <vector>

#include "lcts/scene/scene.h"

namespace lcts {

/// Sets emission `emission` (radiant exitance per RGB channel, >= 0) on what
/// `name` names: a material (its every primitive), an object or a group (their
/// primitives get a copy of their material, named `MATERIAL@NAME`, with that
/// emission). In a scene merged from several files a name also matches the
/// part after its file prefix (`wall` matches `room:wall`). Returns the number
/// of materials, objects and groups matched (0: nothing changed).
int set_emission(Scene& scene, const std::string& name, const Vec3& emission);

/// Every material, object and group name of the scene (for suggestions).
std::vector<std::string> emission_targets(const Scene& scene);

}  // namespace lcts
