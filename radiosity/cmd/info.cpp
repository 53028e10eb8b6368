// `radiosity info SCENE [--json] [--kd-preset paper|default]`: primitive counts
// by type, bounds, materials and kd-tree statistics.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "lcts/kdtree/kdtree.h"
#include "lcts/render/stats.h"
#include "lcts/scene/load.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/enum_option.h"

namespace radiosity::cmd {
namespace {

struct InfoOptions {
    std::string scene;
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

unsigned long long ull(std::uint64_t v) {
    return static_cast<unsigned long long>(v);
}

nlohmann::json vec_json(const lcts::Vec3& v) {
    return nlohmann::json::array({v.x(), v.y(), v.z()});
}

void run_info(const InfoOptions& opt) {
    const lcts::Scene scene = lcts::load_scene(opt.scene);
    const Counts c = count_primitives(scene.geometry);
    const lcts::Aabb box = scene.geometry.bounds();
    const lcts::KdTree tree(scene.geometry, lcts::params_for(opt.preset));
    const lcts::KdStats& kd = tree.stats();

    if (opt.json) {
        nlohmann::json j;
        j["scene"] = opt.scene;
        j["primitives"] = {{"sphere", c.sphere}, {"polygon", c.polygon},
                           {"patch", c.patch},   {"cylinder", c.cylinder},
                           {"cone", c.cone},     {"triangle", c.triangle}};
        j["total"] = scene.primitive_count();
        j["bounds"] = box.empty() ? nlohmann::json()
                                  : nlohmann::json{{"lo", vec_json(box.lo)},
                                                   {"hi", vec_json(box.hi)}};
        j["materials"] = scene.materials.size();
        j["lights"] = scene.lights.size();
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

    std::printf("scene        %s\n", opt.scene.c_str());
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
    std::printf("materials    %zu, lights %zu, camera %s\n", scene.materials.size(),
                scene.lights.size(), scene.camera ? "yes" : "no");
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
    sub->add_option("scene", opt->scene, "Scene file (.nff, .obj, .ply)")->required();
    sub->add_flag("--json", opt->json, "Print JSON instead of text");
    add_enum_option(sub, "--kd-preset", opt->preset, lcts::kKdPresetNames,
                    "kd-tree builder preset");
    sub->callback([opt] { run_info(*opt); });
}

}  // namespace radiosity::cmd
