#include "lcts/scene/load.h"

#include <fstream>

#include "lcts/scene/load_util.h"

namespace lcts {

Scene load_scene(const std::filesystem::path& path, const LoadOptions& options) {
    const std::string name = path.string();
    const std::string ext = detail::to_lower(path.extension().string());
    if (ext != ".nff" && ext != ".obj" && ext != ".ply")
        throw InputError(
            name, 0, "unknown scene format '" + ext + "' (expected .nff, .obj or .ply)");
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(name, 0, "no such file");
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(name, 0, "not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(name, 0, "cannot open file");
    if (ext == ".nff") return load_nff(in, name, options);
    if (ext == ".obj") return load_obj(in, name, path.parent_path(), options);
    return load_ply(in, name, options);
}

namespace {

// Appends primitive `prim` of `from` to `to` (same type and vertices).
void copy_primitive(const Geometry& from, std::uint32_t prim, Geometry& to) {
    switch (from.type(prim)) {
        case PrimType::Triangle: {
            const Triangle& t = from.triangle(prim);
            to.add_triangle(t.v0, t.v0 + t.e1, t.v0 + t.e2);
            break;
        }
        case PrimType::Polygon:
            to.add_polygon(from.polygon_vertices(prim));
            break;
        case PrimType::Patch:
            to.add_polygon(from.polygon_vertices(prim), from.polygon_normals(prim));
            break;
        case PrimType::Sphere:
            to.add_sphere(from.sphere(prim).center, from.sphere(prim).radius);
            break;
        case PrimType::Cone: {
            const Cone& c = from.cone(prim);
            to.add_cone(c.base, c.base_radius, c.apex, c.apex_radius);
            break;
        }
    }
}

// Appends `names` with `prefix` and returns the index of the first.
std::uint32_t append_names(std::vector<std::string>& to,
                           const std::vector<std::string>& names,
                           const std::string& prefix) {
    const auto base = static_cast<std::uint32_t>(to.size());
    for (const std::string& n : names) to.push_back(prefix + n);
    return base;
}

// Per-primitive name indices of `part` shifted by `base` (empty stays kNoName).
void append_name_indices(std::vector<std::uint32_t>& to,
                         const std::vector<std::uint32_t>& from, std::uint32_t count,
                         std::uint32_t base) {
    for (std::uint32_t p = 0; p < count; ++p) {
        const std::uint32_t k = p < from.size() ? from[p] : kNoName;
        to.push_back(k == kNoName ? kNoName : base + k);
    }
}

}  // namespace

Scene load_scenes(const std::vector<std::filesystem::path>& paths,
                  const LoadOptions& options) {
    if (paths.size() == 1) return load_scene(paths[0], options);
    Scene scene;
    for (std::size_t f = 0; f < paths.size(); ++f) {
        const Scene part = load_scene(paths[f], options);
        const std::string prefix = paths[f].stem().string() + ":";
        if (f > 0) scene.source += " + ";
        scene.source += part.source;
        scene.files.push_back(part.source);
        const auto material_base = static_cast<std::uint32_t>(scene.materials.size());
        for (Material m : part.materials) {
            m.name = prefix + m.name;
            scene.materials.push_back(std::move(m));
        }
        const std::uint32_t object_base =
            append_names(scene.object_names, part.object_names, prefix);
        const std::uint32_t group_base =
            append_names(scene.group_names, part.group_names, prefix);
        const std::uint32_t count = part.primitive_count();
        for (std::uint32_t p = 0; p < count; ++p) {
            copy_primitive(part.geometry, p, scene.geometry);
            scene.prim_material.push_back(material_base + part.prim_material[p]);
            scene.prim_line.push_back(part.prim_line[p]);
            scene.prim_file.push_back(static_cast<std::uint32_t>(f));
        }
        append_name_indices(scene.prim_object, part.prim_object, count, object_base);
        append_name_indices(scene.prim_group, part.prim_group, count, group_base);
        if (!scene.camera) scene.camera = part.camera;
        scene.lights.insert(scene.lights.end(), part.lights.begin(), part.lights.end());
        if (f == 0) scene.background = part.background;
        scene.repairs += part.repairs;
    }
    // The name vectors stay empty when no file had names (as load.h says).
    if (scene.object_names.empty()) scene.prim_object.clear();
    if (scene.group_names.empty()) scene.prim_group.clear();
    detail::check_emitted_power(scene, scene.source);
    return scene;
}

}  // namespace lcts
