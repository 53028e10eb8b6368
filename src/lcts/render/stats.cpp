#include "lcts/render/stats.h"

namespace lcts {

std::string kd_preset_name(KdPreset preset) {
    return std::string(name_in(kKdPresetNames, preset));
}

nlohmann::json render_stats_json(const RenderStats& stats, const RenderRunInfo& info) {
    using nlohmann::json;
    json j;
    j["scene"] = info.scene;
    j["method"] = std::string(method_name(info.method));
    j["resolution"] = info.resolution;
    j["threads"] = info.threads;
    j["rays"] = stats.rays;
    j["rays_hit"] = stats.rays_hit;

    // Per-ray traversal figures (the paper's Table 2 columns).
    const double n = stats.rays ? static_cast<double>(stats.rays) : 1.0;
    auto per_ray = [&](std::uint64_t v) -> json {
        if (!stats.has_counters) return nullptr;
        return static_cast<double>(v) / n;
    };
    j["traversal_steps_per_ray"] = per_ray(stats.counters.steps);
    j["interior_steps_per_ray"] = per_ray(stats.counters.interior_steps);
    j["leaves_per_ray"] = per_ray(stats.counters.leaves);
    j["empty_leaves_per_ray"] = per_ray(stats.counters.empty_leaves);
    j["intersections_per_ray"] = per_ray(stats.counters.intersections);

    j["seconds_ray_shooting"] = stats.seconds_ray_shooting;
    j["seconds_shading"] = stats.seconds_shading;
    j["mrays_per_second"] =
        stats.seconds_ray_shooting > 0.0
            ? json(static_cast<double>(stats.rays) / stats.seconds_ray_shooting * 1e-6)
            : json(nullptr);

    // kd-tree and Embree build figures, null when the structure was not built.
    j["kd_preset"] = info.kd_preset ? json(kd_preset_name(*info.kd_preset)) : json();
    if (info.kd) {
        j["kd_nodes"] = info.kd->nodes;
        j["kd_leaves"] = info.kd->leaves;
        j["kd_empty_leaves"] = info.kd->empty_leaves;
        j["kd_max_depth"] = info.kd->max_depth;
        j["kd_sah_cost"] = info.kd->sah_cost;
        j["kd_build_seconds"] = info.kd->build_seconds;
    } else {
        for (const char* key : {"kd_nodes", "kd_leaves", "kd_empty_leaves",
                                "kd_max_depth", "kd_sah_cost", "kd_build_seconds"})
            j[key] = nullptr;
    }
    j["embree_commit_seconds"] =
        info.embree_commit_seconds ? json(*info.embree_commit_seconds) : json();
    return j;
}

}  // namespace lcts
