// Link-visibility benchmark: the solver's whole set of link queries answered by
// each oracle (kd, rope, embree, shaft, hlcts) on the same scenes with the same
// links and samples, at 16, 64 and 256 samples per link on one thread and at 64
// on two (the 2 000-box room at 64 on one thread only).
//
//   build/bin/bench_visibility [--radiosity build/bin/radiosity] [--out docs/results]
//                              [--work out/bench-visibility] [--quick]
//
// Every configuration runs `radiosity solve` in its own process (so peak memory
// is per run) and reads its stats JSON. All oracles give identical answers, so
// the solver makes the same refinement decisions and casts the same segments;
// the benchmark checks that each kd-based oracle's .vtp is byte-identical to kd's.
// Writes visibility.md and visibility.png into --out (keeping the file's
// hand-written "## Discussion" section).
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench/discussion.h"
#include "bench/processes.h"
#include "lcts/render/image.h"
#include "lcts/scene/load.h"
#include "lcts/util/timer.h"
#include "lcts/visibility/oracle.h"
#include "radiosity/elements.h"
#include "radiosity/solver.h"

namespace fs = std::filesystem;

namespace {

struct SceneSpec {
    std::string name;
    std::string generate;  // arguments of `radiosity scene`, empty for a file
    std::string file;      // the scene file (generated into the work folder)
    double eps;
    bool only_64 = false;  // a large scene: 64 samples on one thread only
};

struct Run {
    double vis_seconds = 0, total_seconds = 0, peak_mb = 0;
    double links = 0, rays = 0, without_rays = 0, steps = 0, intersections = 0;
    double boundary_rays = 0, construction_steps = 0, state_bytes = 0;
    std::size_t elements = 0;
    bool identical = true;
};

// The per-link fixed cost of the visibility query, measured in this process on
// the links of one kd solve (one thread): the time to make a link's sample
// segments and kernel weights (link_samples, what every oracle pays per link
// it casts for), best of three passes over all links.
double fixed_cost_us(const std::string& scene_file, double eps, int samples) {
    const lcts::Scene scene = lcts::load_scene(scene_file);
    radiosity::SolverParams params;
    params.visibility = lcts::VisibilityMethod::Kd;
    params.rays = samples;
    params.eps = eps;
    params.threads = 1;
    const radiosity::Solution sol = radiosity::solve(scene, params);
    std::vector<lcts::VisibilityQuery> queries;
    for (std::uint32_t r = 0; r < sol.links.size(); ++r)
        for (const radiosity::Link& l : sol.links[r]) {
            const radiosity::Element& er = sol.elements[r];
            const radiosity::Element& es = sol.elements[l.source];
            lcts::VisibilityQuery q;
            q.receiver = {er.corners(), sol.patches[er.patch].prim};
            q.source = {es.corners(), sol.patches[es.patch].prim};
            q.samples = samples;
            q.seed = radiosity::mix_keys(er.key, es.key);
            queries.push_back(q);
        }
    double sink = 0, best = 1e300;
    for (int pass = 0; pass < 3; ++pass) {
        lcts::Stopwatch clock;
        for (const lcts::VisibilityQuery& q : queries)
            sink += lcts::link_samples(q).weight[0];
        best = std::min(best, clock.seconds());
    }
    if (sink == 12345.678) std::cerr << " ";  // keeps the loop
    return 1e6 * best / std::max<double>(1.0, static_cast<double>(queries.size()));
}

}  // namespace

int main(int argc, char** argv) {
    const auto args =
        lcts::bench::parse_driver_args(argc, argv, "bench_visibility", "out/bench-visibility", {"quick"});
    if (!args) return 2;
    const fs::path &radiosity = args->radiosity, &out_dir = args->out, &work = args->work;
    const bool quick = args->has("quick");
    fs::create_directories(work);
    fs::create_directories(out_dir);

    std::vector<SceneSpec> scenes = {
        {"cornell-box", "", "scenes/cornell-box.obj", 2e-5},
        {"room-small", "room --boxes 10 --seed 1", "", 1e-4},
        {"room-medium", "room --boxes 30 --seed 2", "", 2e-4},
        {"room-large", "room --boxes 60 --seed 3", "", 4e-4},
        {"lit-tetra", "spd tetra --size 5", "", 1e-3},
        {"lit-mount", "spd mount --size 4", "", 1e-4},
        {"room-2000", "room --boxes 2000 --seed 4", "", 4e-4, true},
    };
    if (quick) scenes.resize(2);
    const std::vector<std::string> oracles = {"kd", "rope", "embree", "shaft", "hlcts"};
    // (samples, threads) per scene
    auto configs_of = [](const SceneSpec& s) {
        return s.only_64 ? std::vector<std::pair<int, int>>{{64, 1}}
                         : std::vector<std::pair<int, int>>{{16, 1}, {64, 1}, {256, 1}, {64, 2}};
    };

    for (SceneSpec& s : scenes) {
        if (s.generate.empty()) continue;
        s.file = (work / (s.name + ".obj")).string();
        if (lcts::bench::run(radiosity.string() + " scene " + s.generate + " -o " + s.file +
                " 2>/dev/null"))
            return 1;
    }

    // results[scene][config][oracle]
    std::map<std::string, std::map<std::pair<int, int>, std::map<std::string, Run>>>
        results;
    std::map<std::string, std::map<int, double>> fixed;  // [scene][samples], µs/link
    for (const SceneSpec& s : scenes) {
        const auto configs = configs_of(s);
        for (const auto& cfg : configs)
            if (cfg.second == 1) {
                std::cerr << s.name << " fixed cost, " << cfg.first << " samples\n";
                fixed[s.name][cfg.first] = fixed_cost_us(s.file, s.eps, cfg.first);
            }
        for (const auto& cfg : configs) {
            std::string reference_vtp;
            for (const std::string& o : oracles) {
                const std::string tag = s.name + "-" + o + "-" +
                                        std::to_string(cfg.first) + "-" +
                                        std::to_string(cfg.second);
                const fs::path vtp = work / (tag + ".vtp"), json = work / (tag + ".json");
                std::ostringstream cmd;
                cmd << radiosity.string() << " solve " << s.file << " -o " << vtp
                    << " --stats " << json << " --image " << (work / (tag + ".png"))
                    << " --visibility " << o << " --rays " << cfg.first << " --threads "
                    << cfg.second << " --eps " << s.eps << " --quiet";
                std::cerr << tag << "\n";
                if (lcts::bench::run(cmd.str())) return 1;
                const nlohmann::json j = nlohmann::json::parse(lcts::bench::read_file(json));
                const auto& v = j["visibility"];
                Run r;
                r.vis_seconds = j["seconds"]["visibility"];
                r.total_seconds = j["seconds"]["total"];
                r.peak_mb = j["peak_memory_mb"];
                r.elements = j["elements"];
                r.links = v["links"];
                r.rays = v["rays"];
                r.without_rays = v["links_without_rays"];
                r.steps = v["traversal_steps"];
                r.intersections = v["intersections"];
                r.boundary_rays = v.value("boundary_rays", 0.0);
                r.construction_steps = v.value("construction_steps", 0.0);
                r.state_bytes = v.value("state_bytes", 0.0);
                const std::string bytes = lcts::bench::read_file(vtp);
                if (o == "kd") reference_vtp = bytes;
                r.identical = bytes == reference_vtp;
                results[s.name][cfg][o] = r;
                fs::remove(vtp);
            }
        }
    }

    // Table per scene.
    auto qps = [](const Run& r) { return r.links / std::max(r.vis_seconds, 1e-9); };
    std::ostringstream md;
    md << "# Link visibility: HLCTS against shaft culling, Embree and plain traversal\n\n"
       << "Written by `bench_visibility` (`build/bin/bench_visibility"
       << (quick ? " --quick" : "") << "` from the project root). CPU: " << lcts::bench::cpu_model()
       << ".\n\n"
       << "Each row is one whole `radiosity solve` with the given oracle: the same "
          "links and the same sample segments for every oracle (the `.vtp` column "
          "checks that the solution is byte-identical to kd's, Embree's included: "
          "its float arithmetic may decide a grazing segment differently, which "
          "would show here). *µs/link* is the time spent in the oracle per link "
          "query (summed over threads); it includes the *fixed* cost, measured "
          "separately in this process on the links of a one-thread kd solve: "
          "making the link's sample segments and their kernel weights (each "
          "polygon's fan areas once per link, then one point per sample on each "
          "side). *Own* is µs/link minus the "
          "fixed cost of the links that cast rays. *Ratios* are link queries per "
          "second against Embree's 16-wide coherent occlusion and against kd in "
          "the same configuration. *Zero-ray* links are decided without casting. "
          "*Steps/ray* and *tests/ray* count the sample segments only (hlcts walks "
          "them in packets of eight: a segment's steps are the nodes it enters, "
          "its tests the primitives tested in its lane); building "
          "the HLCTS (boundary segments) or the shaft candidate lists is in "
          "*construction steps/link*. Peak memory is the whole process.\n\n";
    for (const SceneSpec& s : scenes) {
        md << "## " << s.name << " (eps " << s.eps << ")\n\n"
           << "| samples | threads | oracle | elements | link queries | µs/link | "
              "fixed µs/link | own µs/link | vs embree | vs kd | rays/link | zero-ray "
              "links | steps/ray | tests/ray | boundary rays/link | construction "
              "steps/link | state KB/link | peak MB | .vtp |\n"
           << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---"
              "|---|\n";
        for (const auto& cfg : configs_of(s)) {
            const Run& emb = results[s.name][cfg]["embree"];
            const Run& kd = results[s.name][cfg]["kd"];
            const double f = fixed[s.name][cfg.first];
            for (const std::string& o : oracles) {
                const Run& r = results[s.name][cfg][o];
                const double links = std::max(r.links, 1.0);
                const double us = 1e6 * r.vis_seconds / links;
                const double casting = (r.links - r.without_rays) / links;
                auto per_ray = [&](double x) {
                    return o == "embree"
                               ? std::string("–")
                               : std::to_string(x / std::max(r.rays, 1.0)).substr(0, 5);
                };
                char line[640];
                std::snprintf(
                    line, sizeof line,
                    "| %d | %d | %s | %zu | %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | "
                    "%.1f | %.1f%% | %s | %s | %.1f | %.0f | %.2f | %.0f | %s |\n",
                    cfg.first, cfg.second, o.c_str(), r.elements, r.links, us, f,
                    us - f * casting, qps(r) / qps(emb), qps(r) / qps(kd), r.rays / links,
                    100.0 * r.without_rays / links, per_ray(r.steps).c_str(),
                    per_ray(r.intersections).c_str(), r.boundary_rays / links,
                    r.construction_steps / links, r.state_bytes / 1024.0 / links,
                    r.peak_mb, r.identical ? "identical" : "DIFFERS");
                md << line;
            }
        }
        md << "\n";
    }

    // The goals, per room, on one thread.
    md << "## Goals\n\n"
       << "Goals: the best exact (kd-based) oracle >= 1.5x Embree at 64 samples "
          "and >= 2x at 256 in every room; HLCTS at least as fast as shaft "
          "culling from 64 samples on; HLCTS steps per sample <= 0.5x kd's; peak "
          "memory of every oracle <= 2x kd's. Measured (one thread):\n\n"
       << "| scene | samples | best exact oracle | best / embree | hlcts / shaft | "
          "hlcts steps/ray / kd's | largest peak memory / kd's |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const SceneSpec& s : scenes) {
        for (int samples : {64, 256}) {
            if (results[s.name].count({samples, 1}) == 0) continue;
            auto& row = results[s.name][{samples, 1}];
            std::string best = "kd";
            for (const char* o : {"rope", "shaft", "hlcts"})
                if (qps(row[o]) > qps(row[best])) best = o;
            double peak = 0.0;
            for (const std::string& o : oracles)
                peak = std::max(peak, row[o].peak_mb / std::max(row["kd"].peak_mb, 1.0));
            const double kd_spr = row["kd"].steps / std::max(row["kd"].rays, 1.0);
            const double hl_spr = row["hlcts"].steps / std::max(row["hlcts"].rays, 1.0);
            char line[256];
            std::snprintf(line, sizeof line,
                          "| %s | %d | %s | %.2f | %.2f | %.2f | %.2f |\n",
                          s.name.c_str(), samples, best.c_str(),
                          qps(row[best]) / qps(row["embree"]),
                          qps(row["hlcts"]) / qps(row["shaft"]), hl_spr / kd_spr, peak);
            md << line;
        }
    }
    md << "\n";

    // Plot: throughput relative to Embree at 64 samples, one thread, per scene.
    const int bar = 14, gap = 24, h = 240;
    const int w = gap + static_cast<int>(scenes.size()) * (5 * bar + gap);
    lcts::Image plot(w, h, lcts::Vec3(1, 1, 1));
    const std::array<lcts::Vec3, 5> colours = {
        lcts::Vec3(0.5f, 0.5f, 0.5f), lcts::Vec3(0.7f, 0.7f, 0.3f),
        lcts::Vec3(0.2f, 0.4f, 0.8f), lcts::Vec3(0.9f, 0.5f, 0.1f),
        lcts::Vec3(0.1f, 0.6f, 0.2f)};
    double top = 0;
    for (const SceneSpec& s : scenes)
        for (const std::string& o : oracles) {
            const Run& r = results[s.name][{64, 1}][o];
            const Run& e = results[s.name][{64, 1}]["embree"];
            top = std::max(top, (r.links / r.vis_seconds) / (e.links / e.vis_seconds));
        }
    for (std::size_t si = 0; si < scenes.size(); ++si) {
        for (std::size_t oi = 0; oi < oracles.size(); ++oi) {
            const Run& r = results[scenes[si].name][{64, 1}][oracles[oi]];
            const Run& e = results[scenes[si].name][{64, 1}]["embree"];
            const double ratio = (r.links / r.vis_seconds) / (e.links / e.vis_seconds);
            const int bh = static_cast<int>((h - 20) * ratio / top);
            const int x0 =
                gap + static_cast<int>(si) * (5 * bar + gap) + static_cast<int>(oi) * bar;
            for (int y = h - 10 - bh; y < h - 10; ++y)
                for (int x = x0; x < x0 + bar - 2; ++x) plot.at(x, y) = colours[oi];
        }
    }
    // The Embree level (ratio 1).
    const int y1 = h - 10 - static_cast<int>((h - 20) / top);
    for (int x = 0; x < w; ++x) plot.at(x, y1) = lcts::Vec3::Zero();
    lcts::write_png(out_dir / "visibility.png", plot);
    md << "![Link queries per second relative to Embree, 64 samples, 1 "
          "thread](visibility.png)\n\n"
       << "Plot: link queries per second relative to Embree 16-wide (black line = 1), 64 "
          "samples per link, one thread; per scene (in table order) one bar per oracle: "
          "kd "
          "(grey), rope (olive), embree (blue), shaft (orange), hlcts (green).\n";
    const std::string discussion =
        lcts::bench::kept_discussion(out_dir / "visibility.md");
    std::ofstream(out_dir / "visibility.md") << md.str() << discussion;
    std::cerr << "wrote " << (out_dir / "visibility.md") << "\n";
    return 0;
}
