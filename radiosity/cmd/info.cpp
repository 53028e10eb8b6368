// `radiosity info SCENE... [--strict] [--light NAME=R,G,B] [--json]
// [--kd-preset paper|default]`: primitive counts by type, bounds, materials,
// lights, which way each material's faces face the lights, and kd-tree
// statistics.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "lcts/kdtree/kdtree.h"
#include "lcts/render/stats.h"
#include "lcts/scene/orientation.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/enum_option.h"
#include "radiosity/cmd/scene_input.h"

namespace radiosity::cmd {
namespace {

struct InfoOptions {
    SceneInput input;
    bool json = false;
    lcts::KdPreset preset = lcts::KdPreset::Default;
};

// Primitive counts in the categories of the SPD tables: NFF `c` with equal
// radii is a cylinder, otherwise a cone.
struct Counts {
    std::uint64_t sphere = 0, polygon = 0, patch = 0, cylinder = 0, cone = 0,
                  triangle = 0;
};

Counts count_primitives(const lcts::Geometry& g) {
    Counts c;
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        switch (g.type(p)) {
            case lcts::PrimType::Sphere:
                ++c.sphere;
                break;
            case lcts::PrimType::Polygon:
                ++c.polygon;
                break;
            case lcts::PrimType::Patch:
                ++c.patch;
                break;
            case lcts::PrimType::Triangle:
                ++c.triangle;
                break;
            case lcts::PrimType::Cone: {
                const lcts::Cone& cone = g.cone(p);
                ++(cone.base_radius == cone.apex_radius ? c.cylinder : c.cone);
                break;
            }
        }
    }
    return c;
}

// Faces of one material by how their front faces the lights (lcts::Facing).
struct MaterialFacing {
    std::uint64_t faces = 0, towards = 0, away = 0, neither = 0, lights = 0;
};

std::vector<MaterialFacing> facing_by_material(const lcts::Scene& scene) {
    std::vector<MaterialFacing> out(scene.materials.size());
    const std::vector<lcts::Facing> facing = lcts::facing_lights(scene);
    for (std::uint32_t p = 0; p < scene.primitive_count(); ++p) {
        MaterialFacing& m = out[scene.prim_material[p]];
        ++m.faces;
        switch (facing[p]) {
            case lcts::Facing::Towards:
                ++m.towards;
                break;
            case lcts::Facing::Away:
                ++m.away;
                break;
            case lcts::Facing::Neither:
                ++m.neither;
                break;
            case lcts::Facing::Light:
                ++m.lights;
                break;
        }
    }
    return out;
}

unsigned long long ull(std::uint64_t v) {
    return static_cast<unsigned long long>(v);
}

nlohmann::json vec_json(const lcts::Vec3& v) {
    return nlohmann::json::array({v.x(), v.y(), v.z()});
}

void run_info(const InfoOptions& opt) {
    const lcts::Scene scene = load_input(opt.input);
    const Counts c = count_primitives(scene.geometry);
    const std::vector<MaterialFacing> facing = facing_by_material(scene);
    std::uint64_t emitting_faces = 0, emitting_materials = 0;
    for (const MaterialFacing& m : facing) {
        emitting_faces += m.lights;
        emitting_materials += m.lights > 0 ? 1 : 0;
    }
    // Lights: the emitting faces (a material with emission, e.g. MTL Ke) and
    // the point lights (NFF `l`, which the radiosity solver does not use).
    const std::uint64_t lights = emitting_faces + scene.lights.size();
    const lcts::Aabb box = scene.geometry.bounds();
    const lcts::KdTree tree(scene.geometry, lcts::params_for(opt.preset));
    const lcts::KdStats& kd = tree.stats();

    if (opt.json) {
        nlohmann::json j;
        j["scene"] = scene.source;
        j["primitives"] = {{"sphere", c.sphere}, {"polygon", c.polygon},
                           {"patch", c.patch},   {"cylinder", c.cylinder},
                           {"cone", c.cone},     {"triangle", c.triangle}};
        j["total"] = scene.primitive_count();
        j["bounds"] = box.empty() ? nlohmann::json()
                                  : nlohmann::json{{"lo", vec_json(box.lo)},
                                                   {"hi", vec_json(box.hi)}};
        j["materials"] = scene.materials.size();
        j["lights"] = lights;
        j["emitting_faces"] = emitting_faces;
        j["emitting_materials"] = emitting_materials;
        j["point_lights"] = scene.lights.size();
        nlohmann::json per_material = nlohmann::json::array();
        for (std::size_t m = 0; m < facing.size(); ++m)
            per_material.push_back({{"material", scene.materials[m].name},
                                    {"faces", facing[m].faces},
                                    {"towards", facing[m].towards},
                                    {"away", facing[m].away},
                                    {"neither", facing[m].neither},
                                    {"emitting", facing[m].lights}});
        j["facing"] = std::move(per_material);
        j["camera"] = scene.camera.has_value();
        j["kd"] = {{"preset", lcts::kd_preset_name(opt.preset)},
                   {"nodes", kd.nodes},
                   {"leaves", kd.leaves},
                   {"empty_leaves", kd.empty_leaves},
                   {"max_depth", kd.max_depth},
                   {"mean_leaf_depth", kd.mean_leaf_depth},
                   {"refs_per_leaf", kd.refs_per_leaf},
                   {"max_refs_per_leaf", kd.max_refs_per_leaf},
                   {"sah_cost", kd.sah_cost},
                   {"bytes", kd.bytes},
                   {"build_seconds", kd.build_seconds}};
        std::cout << j.dump(2) << "\n";
        return;
    }

    std::printf("scene        %s\n", scene.source.c_str());
    std::printf(
        "primitives   %u total: %llu sphere, %llu polygon, %llu patch, %llu cylinder, "
        "%llu cone, %llu triangle\n",
        scene.primitive_count(), ull(c.sphere), ull(c.polygon), ull(c.patch),
        ull(c.cylinder), ull(c.cone), ull(c.triangle));
    if (box.empty()) {
        std::printf("bounds       (empty)\n");
    } else {
        std::printf("bounds       (%g, %g, %g) .. (%g, %g, %g)\n", box.lo.x(), box.lo.y(),
                    box.lo.z(), box.hi.x(), box.hi.y(), box.hi.z());
    }
    std::printf(
        "materials    %zu, lights %llu (emitting faces: %llu, of materials: %llu; point "
        "lights: %zu), camera %s\n",
        scene.materials.size(), ull(lights), ull(emitting_faces), ull(emitting_materials),
        scene.lights.size(), scene.camera ? "yes" : "no");
    std::printf("facing       faces whose front (counter-clockwise side) faces towards / "
                "away from the lights, per material:\n");
    for (std::size_t m = 0; m < facing.size(); ++m) {
        const MaterialFacing& f = facing[m];
        if (f.faces == 0) continue;
        std::printf("             %-20s faces %llu: %llu towards, %llu away, %llu "
                    "neither, %llu emitting\n",
                    scene.materials[m].name.c_str(), ull(f.faces), ull(f.towards),
                    ull(f.away), ull(f.neither), ull(f.lights));
    }
    std::printf(
        "kd-tree      preset %s: %u nodes, %u leaves (%u empty), max depth %d, mean "
        "leaf depth %.2f\n",
        lcts::kd_preset_name(opt.preset).c_str(), kd.nodes, kd.leaves, kd.empty_leaves,
        kd.max_depth, kd.mean_leaf_depth);
    std::printf(
        "             %.2f refs per non-empty leaf (max %u), SAH cost %.2f, %.1f KiB, "
        "built in %.3f s\n",
        kd.refs_per_leaf, kd.max_refs_per_leaf, kd.sah_cost, kd.bytes / 1024.0,
        kd.build_seconds);
}

}  // namespace

void add_info_command(CLI::App& app) {
    auto opt = std::make_shared<InfoOptions>();
    CLI::App* sub =
        app.add_subcommand("info", "Print scene and kd-tree statistics of a scene file");
    add_scene_input_options(sub, opt->input, false, false);
    sub->add_flag("--json", opt->json, "Print JSON instead of text");
    add_enum_option(sub, "--kd-preset", opt->preset, lcts::kKdPresetNames,
                    "kd-tree builder preset");
    sub->callback([opt] { run_info(*opt); });
}

}  // namespace radiosity::cmd
