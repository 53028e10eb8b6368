#include "radiosity/stats_json.h"

#include <fstream>
#include <string>

namespace radiosity {

using lcts::Vec3;

double peak_memory_mb() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    }
    return 0.0;
}

nlohmann::json stats_json(const lcts::Scene& scene, const Solution& sol,
                          const SolverParams& params, const RunSeconds& seconds,
                          const std::string& command_line) {
    const SolveStats& st = sol.stats;
    nlohmann::json j;
    j["version"] = LCTS_VERSION;
    j["command_line"] = command_line;
    j["scene"] = scene.source;
    j["elements"] = st.leaves;
    j["elements_total"] = st.elements;
    j["links"] = st.links;
    j["links_per_element"] =
        st.leaves > 0 ? static_cast<double>(st.links) / static_cast<double>(st.leaves)
                      : 0.0;
    j["clusters"] = st.clusters;
    j["cluster_links"] = st.cluster_links;
    j["refinement_rounds"] = st.refinement_rounds;
    j["iterations"] = st.iterations;
    j["final_change"] = st.final_change;
    j["visibility_rays"] = st.visibility.rays;
    j["seconds"] = {{"load", seconds.load},
                    {"setup", st.seconds_setup},
                    {"patches", st.seconds_patches},
                    {"refine", st.seconds_refine},
                    {"visibility", st.seconds_visibility},
                    {"solve", st.seconds_solve},
                    {"checks", seconds.checks},
                    {"output", seconds.output},
                    {"total", seconds.total}};
    j["visibility"] = {{"method", std::string(lcts::method_name(params.visibility))},
                       {"links", st.visibility.links},
                       {"rays", st.visibility.rays},
                       {"traversal_steps", st.visibility.traversal_steps},
                       {"intersections", st.visibility.intersections},
                       {"links_without_rays", st.visibility.links_without_rays},
                       {"boundary_rays", st.visibility.boundary_rays},
                       {"construction_steps", st.visibility.construction_steps},
                       {"state_entries", st.visibility.state_entries},
                       {"state_bytes", st.visibility.state_bytes}};
    j["energy"] = {
        {"emitted", st.emitted}, {"absorbed", st.absorbed}, {"escaped", st.escaped}};
    const lcts::LoadRepairs& r = scene.repairs;
    j["repairs"] = {{"merged_vertices", r.merged_vertices},
                    {"degenerate_faces", r.degenerate_faces},
                    {"nonplanar_faces", r.nonplanar_faces},
                    {"duplicate_faces", r.duplicate_faces}};
    j["peak_memory_mb"] = peak_memory_mb();
    j["threads"] = st.threads;
    j["max_memory_mb"] = static_cast<double>(params.max_memory) / 1048576.0;
    j["budget_reached"] = st.budget_reached;
    j["eps"] = params.eps;
    j["receiver_variation"] = params.receiver_variation;
    j["source_variation"] = params.source_variation;
    j["min_area"] = params.min_area;
    j["tolerance"] = params.tolerance;
    j["rays_per_link"] = params.rays;
    j["clustering"] = st.clustered;
    j["form_factor_points"] = params.ff_points;
    nlohmann::json patches = nlohmann::json::array();
    for (std::uint32_t p = 0; p < sol.patches.size(); ++p) {
        const InputPatch& ip = sol.patches[p];
        const Vec3& b = sol.elements[p].radiosity;
        patches.push_back({{"id", p},
                           {"primitive", ip.prim},
                           {"material", scene.materials[ip.material].name},
                           {"area", ip.area},
                           {"radiosity_avg", {b.x(), b.y(), b.z()}}});
    }
    j["patches"] = std::move(patches);
    return j;
}

}  // namespace radiosity
