#pragma once
// Input patches of the radiosity solver: the scene's planar primitives cut into
// convex triangles and quads, with their RGB reflectance and emission.

#include <array>
#include <cstdint>
#include <vector>

#include "lcts/scene/scene.h"

namespace radiosity {

/// A convex planar triangle (count 3) or quad (count 4) cut from one scene
/// primitive, vertices counter-clockwise about `normal` (the primitive's
/// orientation: the side that emits and receives).
struct InputPatch {
    std::array<lcts::Vec3, 4> v{};
    int count = 3;
    std::uint32_t prim = lcts::kNoPrimitive;  ///< source primitive id
    std::uint32_t twin = lcts::kNoPrimitive;  ///< prim's back-to-back twin, if any
    std::uint32_t material = 0;               ///< index into Scene::materials
    lcts::Vec3 normal = lcts::Vec3::UnitZ();  ///< unit normal
    double area = 0.0;
    lcts::Vec3 reflectance = lcts::Vec3::Constant(0.75f);  ///< per channel, [0,1)
    lcts::Vec3 emission = lcts::Vec3::Zero();              ///< radiant exitance, >= 0
    bool two_sided = false;  ///< its material is two-sided (see make_patches)
};

/// Cuts every triangle, polygon and patch primitive of `scene` into patches:
/// triangles and convex quads are kept; convex n-gons (n > 4) become a strip of
/// quads (plus a triangle for odd n) paired from both ends of the vertex loop;
/// concave polygons are ear-clipped into triangles. The footprints of solids
/// resting on a primitive (lcts::FootprintFinder::open_pieces, tolerance
/// lcts::contact_tolerance) are cut out first: the convex pieces left around them
/// become patches the same way, and the covered part makes none. Spheres and
/// cones make no patches (they only occlude). Zero-area pieces are dropped. A
/// piece of a two-sided material (lcts::Material::two_sided) is followed by its
/// back: the same piece reversed, on the same primitive, so that each side is
/// one element that emits and receives on its own. Each patch names its
/// primitive's back-to-back twin (lcts::back_to_back_twins, the same
/// tolerance), which its links' segments ignore.
/// Throws lcts::InputError (file Scene::source, line Scene::prim_line of the
/// primitive) when a used material's reflectance is outside [0,1) or its
/// emission is negative or not finite.
std::vector<InputPatch> make_patches(const lcts::Scene& scene);

}  // namespace radiosity
