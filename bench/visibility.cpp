// Link-visibility benchmark: the solver's whole set of link queries answered by
// each oracle (kd, rope, embree, shaft, hlcts) on the same scenes with the same
// links and samples, at 16, 64 and 256 samples per link, 1 and 2 threads.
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
#include "lcts/render/image.h"

namespace fs = std::filesystem;

namespace {

struct SceneSpec {
    std::string name;
    std::string generate;  // arguments of `radiosity scene`, empty for a file
    std::string file;      // the scene file (generated into the work folder)
    double eps;
};

struct Run {
    double vis_seconds = 0, total_seconds = 0, peak_mb = 0;
    double links = 0, rays = 0, without_rays = 0, steps = 0, intersections = 0;
    double boundary_rays = 0, construction_steps = 0, state_bytes = 0;
    std::size_t elements = 0;
    bool identical = true;
};

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

int run(const std::string& command) {
    const int rc = std::system(command.c_str());
    if (rc != 0) std::cerr << "command failed (" << rc << "): " << command << "\n";
    return rc;
}

std::string cpu_line() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
    fs::path radiosity = "build/bin/radiosity", out_dir = "docs/results",
             work = "out/bench-visibility";
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--radiosity" && i + 1 < argc)
            radiosity = argv[++i];
        else if (a == "--out" && i + 1 < argc)
            out_dir = argv[++i];
        else if (a == "--work" && i + 1 < argc)
            work = argv[++i];
        else if (a == "--quick")
            quick = true;
        else {
            std::cerr
                << "usage: bench_visibility [--radiosity BIN] [--out DIR] [--work DIR] "
                   "[--quick]\n";
            return 2;
        }
    }
    fs::create_directories(work);
    fs::create_directories(out_dir);

    std::vector<SceneSpec> scenes = {
        {"cornell-box", "", "scenes/cornell-box.obj", 2e-5},
        {"room-small", "room --boxes 10 --seed 1", "", 1e-4},
        {"room-medium", "room --boxes 30 --seed 2", "", 2e-4},
        {"room-large", "room --boxes 60 --seed 3", "", 4e-4},
        {"lit-tetra", "spd tetra --size 3", "", 1e-4},
        {"lit-mount", "spd mount --size 3", "", 1e-4},
    };
    if (quick) scenes.resize(2);
    const std::vector<std::string> oracles = {"kd", "rope", "embree", "shaft", "hlcts"};
    const std::vector<std::pair<int, int>> configs = {
        {16, 1}, {64, 1}, {256, 1}, {64, 2}};

    for (SceneSpec& s : scenes) {
        if (s.generate.empty()) continue;
        s.file = (work / (s.name + ".obj")).string();
        if (run(radiosity.string() + " scene " + s.generate + " -o " + s.file +
                " 2>/dev/null"))
            return 1;
    }

    // results[scene][config][oracle]
    std::map<std::string, std::map<std::pair<int, int>, std::map<std::string, Run>>>
        results;
    for (const SceneSpec& s : scenes) {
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
                if (run(cmd.str())) return 1;
                const nlohmann::json j = nlohmann::json::parse(read_file(json));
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
                const std::string bytes = read_file(vtp);
                if (o == "kd") reference_vtp = bytes;
                r.identical = bytes == reference_vtp;
                results[s.name][cfg][o] = r;
                fs::remove(vtp);
            }
        }
    }

    // Table per scene.
    std::ostringstream md;
    md << "# Link visibility: HLCTS against shaft culling, Embree and plain traversal\n\n"
       << "Written by `bench_visibility` (`build/bin/bench_visibility"
       << (quick ? " --quick" : "") << "` from the project root). CPU: " << cpu_line()
       << ".\n\n"
       << "Each row is one whole `radiosity solve` with the given oracle: the same links "
          "and "
          "the same sample segments for every oracle (the `.vtp` column checks that the "
          "solution "
          "is byte-identical to kd's; Embree's own float arithmetic makes grazing "
          "segments differ, so its .vtp is not compared). *Queries/s* = link queries / "
          "seconds spent in the "
          "oracle; "
          "*ratio* is against Embree's 16-wide coherent occlusion in the same run. "
          "*Steps/ray* "
          "and *tests/ray* count the sample segments only; building the HLCTS (boundary "
          "segments) "
          "or the shaft candidate lists is in *construction steps/link*. Peak memory is "
          "the "
          "whole process.\n\n";
    for (const SceneSpec& s : scenes) {
        md << "## " << s.name << " (eps " << s.eps << ")\n\n"
           << "| samples | threads | oracle | elements | link queries | queries/s | "
              "ratio vs "
              "embree | rays/link | links w/o rays | steps/ray | tests/ray | boundary "
              "rays/link | construction steps/link | state KB/link | peak MB | .vtp |\n"
           << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& cfg : configs) {
            const Run& emb = results[s.name][cfg]["embree"];
            for (const std::string& o : oracles) {
                const Run& r = results[s.name][cfg][o];
                const double qps = r.links / std::max(r.vis_seconds, 1e-9);
                const double eqps = emb.links / std::max(emb.vis_seconds, 1e-9);
                char line[512];
                std::snprintf(
                    line, sizeof line,
                    "| %d | %d | %s | %zu | %.0f | %.0f | %.2f | %.1f | %.1f%% | %s | "
                    "%s | %.1f | %.0f | %.2f | %.0f | %s |\n",
                    cfg.first, cfg.second, o.c_str(), r.elements, r.links, qps,
                    qps / eqps, r.rays / std::max(r.links, 1.0),
                    100.0 * r.without_rays / std::max(r.links, 1.0),
                    o == "embree" ? "–"
                                  : std::to_string(r.steps / std::max(r.rays, 1.0))
                                        .substr(0, 5)
                                        .c_str(),
                    o == "embree"
                        ? "–"
                        : std::to_string(r.intersections / std::max(r.rays, 1.0))
                              .substr(0, 5)
                              .c_str(),
                    r.boundary_rays / std::max(r.links, 1.0),
                    r.construction_steps / std::max(r.links, 1.0),
                    r.state_bytes / 1024.0 / std::max(r.links, 1.0), r.peak_mb,
                    o == "embree" ? "–" : (r.identical ? "identical" : "DIFFERS"));
                md << line;
            }
        }
        md << "\n";
    }

    // The goals, per scene, at 64 and 256 samples on one thread.
    md << "## Goals\n\n"
       << "HLCTS link-visibility throughput >= 2x Embree's and >= 1.5x shaft culling's "
          "(64 "
          "samples per link and above), traversal steps per ray <= 30% of kd's. "
          "Measured:\n\n"
       << "| scene | samples | hlcts / embree | hlcts / shaft | hlcts steps/ray / kd's | "
          "steps saved per link | construction steps per link |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const SceneSpec& s : scenes) {
        for (int samples : {64, 256}) {
            auto& row = results[s.name][{samples, 1}];
            auto qps = [&](const std::string& o) {
                return row[o].links / std::max(row[o].vis_seconds, 1e-9);
            };
            const double kd_spr = row["kd"].steps / std::max(row["kd"].rays, 1.0);
            const double hl_spr = row["hlcts"].steps / std::max(row["hlcts"].rays, 1.0);
            const double links = std::max(row["hlcts"].links, 1.0);
            char line[256];
            std::snprintf(line, sizeof line,
                          "| %s | %d | %.2f | %.2f | %.2f | %.0f | %.0f |\n",
                          s.name.c_str(), samples, qps("hlcts") / qps("embree"),
                          qps("hlcts") / qps("shaft"), hl_spr / kd_spr,
                          (kd_spr - hl_spr) * row["hlcts"].rays / links,
                          row["hlcts"].construction_steps / links);
            md << line;
        }
    }
    md << "\nWhat bounds HLCTS here: a link's cut is built from its boundary segments "
          "(every vertex pair, traced over the whole segment; a refined link keeps the "
          "segments it shares with its parent, and siblings trace their common new "
          "segments once) and saves each sample only the steps from the root down to the "
          "cut. The "
          "cut "
          "descends only where every boundary segment's entry and exit coordinates are "
          "provably on one side of a split (the paper's convexity argument fails in "
          "floating "
          "point otherwise), and radiosity shafts are wide, so most cuts stay near the "
          "root. "
          "The last two columns compare the kd steps HLCTS saves per link with the steps "
          "its "
          "construction costs; besides steps, every state allocates its traversal trees "
          "(state KB/link above).\n\n";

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
