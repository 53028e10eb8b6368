#pragma once
// A parsed scene description: primitives, materials, optional camera and lights.
// Runtime structures (kd-tree, Embree scene, solver elements) are built from it
// and live elsewhere.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lcts/geometry/primitives.h"

namespace lcts {

/// Surface description. `reflectance` (diffuse albedo per RGB channel, in [0,1))
/// and `emission` (radiant exitance, >= 0) are what the radiosity solver uses.
/// NFF `f` lines give reflectance = colour × Kd; OBJ/MTL give Kd and Ke.
struct Material {
    std::string name;
    Vec3 color = Vec3::Constant(0.75f);  ///< display colour (NFF colour, MTL Kd)
    Vec3 reflectance = Vec3::Constant(0.75f);
    Vec3 emission = Vec3::Zero();
    /// Emits and receives on both sides (`radiosity solve --two-sided`);
    /// otherwise only on the front, the side counter-clockwise vertex order
    /// faces (right-hand rule).
    bool two_sided = false;
};

/// Pinhole camera in NFF's convention: `angle` (degrees) is the full angle
/// between the centres of the first and last pixel rows and columns; the image
/// is square. right = normalize(dir × up), up' = right × dir, row 0 at the top.
struct Camera {
    Vec3 from = Vec3(0, 0, -1);
    Vec3 at = Vec3::Zero();
    Vec3 up = Vec3::UnitY();
    float angle = 45.0f;
    float hither = 0.0f;
    int resolution = 512;

    /// The primary ray through the centre of pixel (x, y) of a res×res image;
    /// dir is unit length, tmin = hither, tmax = infinity.
    Ray primary_ray(int x, int y, int res) const;
};

struct PointLight {
    Vec3 position;
    Vec3 color = Vec3::Ones();
};

/// What a tolerant load (LoadOptions::repair) changed, by kind; all zero when
/// nothing was repaired.
struct LoadRepairs {
    std::uint64_t merged_vertices = 0;   ///< consecutive duplicate vertices merged
    std::uint64_t degenerate_faces = 0;  ///< zero-area faces dropped
    std::uint64_t nonplanar_faces = 0;   ///< non-planar faces cut into triangles
    std::uint64_t duplicate_faces = 0;   ///< exactly coincident faces dropped

    LoadRepairs& operator+=(const LoadRepairs& o) {
        merged_vertices += o.merged_vertices;
        degenerate_faces += o.degenerate_faces;
        nonplanar_faces += o.nonplanar_faces;
        duplicate_faces += o.duplicate_faces;
        return *this;
    }
};

/// The name index of a primitive without an object or group name.
inline constexpr std::uint32_t kNoName = 0xffffffffu;

struct Scene {
    std::string source;  ///< file the scene came from, or a built-in name
    /// Scenes merged from several files (load_scenes): the files, and per
    /// primitive the index of its file. Both empty for one file (Scene::source).
    std::vector<std::string> files;
    std::vector<std::uint32_t> prim_file;
    Geometry geometry;
    std::vector<std::uint32_t> prim_material;  ///< material index per primitive
    std::vector<std::uint32_t> prim_line;      ///< source line per primitive (0: none)
    /// Names of the OBJ objects (`o`) and groups (`g`) primitives belong to.
    std::vector<std::string> object_names, group_names;
    /// Per primitive: index into object_names / group_names, or kNoName. Each
    /// vector is either empty (the format has no such names: NFF, PLY,
    /// generated scenes) or holds one entry per primitive.
    std::vector<std::uint32_t> prim_object, prim_group;
    std::vector<Material> materials;
    std::optional<Camera> camera;
    std::vector<PointLight> lights;
    Vec3 background = Vec3::Zero();
    LoadRepairs repairs;  ///< what the loader repaired

    std::uint32_t primitive_count() const { return geometry.size(); }
    const Material& material_of(std::uint32_t prim) const {
        return materials[prim_material[prim]];
    }
    /// The file primitive `prim` came from (for messages with Scene::prim_line).
    const std::string& source_of(std::uint32_t prim) const {
        return prim < prim_file.size() ? files[prim_file[prim]] : source;
    }
};

}  // namespace lcts
