// Ray-casting throughput: kd-tree traversals (hierarchical TA_B^rec, ropes)
// against Embree (rtcIntersect1, rtcIntersect16, rtcIntersect1M) on the SPD
// scenes' primary rays, and occlusion of random surface-to-surface segments in
// the Cornell box; kd-tree build time against Embree's commit time. Writes a
// Markdown report.
//
//   bench_raycast [--spd DIR] [--cornell FILE] [--res N] [--repeat N]
//                 [--threads 1,2] [--preset default|paper] [--segments N]
//                 [--out FILE]
//
// A "## Discussion" section at the end of an existing report is kept, so the
// analysis written by hand survives a re-run.
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lcts/geometry/polygon.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/load.h"
#include "lcts/traverse/traverse.h"
#include "lcts/util/output_files.h"
#include "lcts/util/timer.h"
#include "lcts/visibility/embree_scene.h"

namespace {

using namespace lcts;
namespace fs = std::filesystem;

struct Options {
    fs::path spd = "../shared/data/spd";
    fs::path cornell = "scenes/cornell-box.obj";
    fs::path out = "docs/results/raycast.md";
    int res = 1024;
    int repeat = 2;
    int segments = 1 << 20;
    std::vector<int> threads{1, 2};
    KdPreset preset = KdPreset::Default;
};

// Primary rays in tile order: 16×16 tiles, each made of 4×4 blocks, so that
// every 16 consecutive rays form a 4×4 pixel square (for rtcIntersect16) and
// every 256 a 16×16 tile (for the coherent stream).
std::vector<Ray> primary_rays(const Camera& cam, int res) {
    std::vector<Ray> rays;
    rays.reserve(static_cast<std::size_t>(res) * res);
    for (int ty = 0; ty < res; ty += 16)
        for (int tx = 0; tx < res; tx += 16)
            for (int by = ty; by < std::min(ty + 16, res); by += 4)
                for (int bx = tx; bx < std::min(tx + 16, res); bx += 4)
                    for (int y = by; y < std::min(by + 4, res); ++y)
                        for (int x = bx; x < std::min(bx + 4, res); ++x)
                            rays.push_back(cam.primary_ray(x, y, res));
    return rays;
}

// A point on a flat primitive (area-uniform over its ear triangles).
Vec3 sample_point(const Geometry& g, std::uint32_t p, std::mt19937_64& rng) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<Vec3> v;
    std::vector<std::array<std::uint32_t, 3>> tris;
    if (g.type(p) == PrimType::Triangle) {
        const Triangle& t = g.triangle(p);
        v = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        tris = {{0, 1, 2}};
    } else {
        const auto pv = g.polygon_vertices(p);
        v.assign(pv.begin(), pv.end());
        tris = lcts::triangulate_polygon(v, g.polygon(p).axis_u, g.polygon(p).axis_v);
    }
    std::vector<double> area;
    for (const auto& t : tris)
        area.push_back((v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).norm());
    std::discrete_distribution<std::size_t> pick(area.begin(), area.end());
    const auto& t = tris[pick(rng)];
    float a = u(rng), b = u(rng);
    if (a + b > 1.0f) a = 1.0f - a, b = 1.0f - b;
    return v[t[0]] + a * (v[t[1]] - v[t[0]]) + b * (v[t[2]] - v[t[0]]);
}

// Random segments between points of two different flat primitives, with the
// two primitives to ignore (the solver's visibility query).
void surface_segments(const Geometry& g, int n, std::vector<Ray>& rays,
                      std::vector<IgnorePrims>& ignore) {
    std::vector<std::uint32_t> flat;
    for (std::uint32_t p = 0; p < g.size(); ++p)
        if (g.type(p) != PrimType::Sphere && g.type(p) != PrimType::Cone)
            flat.push_back(p);
    std::mt19937_64 rng(42);
    while (static_cast<int>(rays.size()) < n && flat.size() >= 2) {
        const std::uint32_t p = flat[rng() % flat.size()], q = flat[rng() % flat.size()];
        if (p == q) continue;
        Ray r;
        r.org = sample_point(g, p, rng);
        r.dir = sample_point(g, q, rng) - r.org;
        r.tmin = 0.0f;
        r.tmax = 1.0f;
        rays.push_back(r);
        ignore.push_back(IgnorePrims{p, q});
    }
}

// Runs `body(first, last)` over [0, n) in chunks of 256 on the TBB pool and
// returns the best wall time of `repeat` runs.
double best_time(std::size_t n, int repeat,
                 const std::function<void(std::size_t, std::size_t)>& body) {
    double best = 1e30;
    for (int r = 0; r < repeat; ++r) {
        const Stopwatch clock;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                          [&](const auto& range) { body(range.begin(), range.end()); });
        best = std::min(best, clock.seconds());
    }
    return best;
}

struct Row {
    std::string scene;
    std::uint32_t prims = 0;
    int threads = 0;
    std::map<std::string, double> mrays;  // method → Mrays/s
    std::map<std::string, std::uint64_t> hits;
};

struct BuildRow {
    std::string scene;
    std::uint32_t prims = 0;
    int threads = 0;
    double kd_seconds = 0, embree_commit = 0, embree_setup = 0;
    std::uint32_t embree_tris = 0;
};

const std::vector<std::string> kClosestMethods{"hierarchical", "rope", "embree_1",
                                               "embree_16", "embree_1M"};

// Closest-hit throughput of every method on `rays`.
Row bench_closest(const std::string& name, const Geometry& g, const KdTree& tree,
                  const EmbreeScene& embree, const std::vector<Ray>& rays, int threads,
                  int repeat) {
    Row row;
    row.scene = name;
    row.prims = g.size();
    row.threads = threads;
    std::vector<Hit> hits(rays.size());
    tbb::enumerable_thread_specific<TraversalCounters> counters;
    const std::span<const Ray> all(rays);
    const std::span<Hit> out(hits);
    auto record = [&](const std::string& method, double secs) {
        row.mrays[method] = rays.size() / secs * 1e-6;
        std::uint64_t n = 0;
        for (const Hit& h : hits) n += h.valid();
        row.hits[method] = n;
    };
    record("hierarchical",
           best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               TraversalCounters& c = counters.local();
               for (std::size_t i = a; i < b; ++i)
                   hits[i] = closest_hit(tree, rays[i], c);
           }));
    record("rope", best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               TraversalCounters& c = counters.local();
               for (std::size_t i = a; i < b; ++i)
                   hits[i] = closest_hit_rope(tree, rays[i], c);
           }));
    record("embree_1", best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               embree.closest_hits(all.subspan(a, b - a), out.subspan(a, b - a),
                                   EmbreePath::Single, false);
           }));
    record("embree_16", best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               embree.closest_hits(all.subspan(a, b - a), out.subspan(a, b - a),
                                   EmbreePath::Packet16, true);
           }));
    record("embree_1M", best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               embree.closest_hits(all.subspan(a, b - a), out.subspan(a, b - a),
                                   EmbreePath::Stream, true);
           }));
    return row;
}

// Occlusion throughput (segments with their ignore lists).
Row bench_occlusion(const std::string& name, const Geometry& g, const KdTree& tree,
                    const EmbreeScene& embree, const std::vector<Ray>& rays,
                    const std::vector<IgnorePrims>& ignore, int threads, int repeat) {
    Row row;
    row.scene = name;
    row.prims = g.size();
    row.threads = threads;
    std::vector<std::uint8_t> occ(rays.size());
    tbb::enumerable_thread_specific<TraversalCounters> counters;
    const std::span<const Ray> all(rays);
    const std::span<const IgnorePrims> ign(ignore);
    const std::span<std::uint8_t> out(occ);
    auto record = [&](const std::string& method, double secs) {
        row.mrays[method] = rays.size() / secs * 1e-6;
        std::uint64_t n = 0;
        for (std::uint8_t o : occ) n += o;
        row.hits[method] = n;
    };
    record("hierarchical",
           best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               TraversalCounters& c = counters.local();
               for (std::size_t i = a; i < b; ++i)
                   occ[i] = any_hit(tree, rays[i], c, ignore[i]);
           }));
    record("rope", best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               TraversalCounters& c = counters.local();
               for (std::size_t i = a; i < b; ++i)
                   occ[i] = any_hit_rope(tree, rays[i], c, ignore[i]);
           }));
    record("embree_1", best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               embree.occluded(all.subspan(a, b - a), out.subspan(a, b - a),
                               EmbreePath::Single, false, ign.subspan(a, b - a));
           }));
    record("embree_16", best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               embree.occluded(all.subspan(a, b - a), out.subspan(a, b - a),
                               EmbreePath::Packet16, false, ign.subspan(a, b - a));
           }));
    record("embree_1M", best_time(rays.size(), repeat, [&](std::size_t a, std::size_t b) {
               embree.occluded(all.subspan(a, b - a), out.subspan(a, b - a),
                               EmbreePath::Stream, false, ign.subspan(a, b - a));
           }));
    return row;
}

std::string cpu_line() {
    std::ifstream in("/proc/cpuinfo");
    std::string line, model;
    int cores = 0;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0 && model.empty())
            model = line.substr(line.find(':') + 2);
        if (line.rfind("processor", 0) == 0) ++cores;
    }
    return (model.empty() ? std::string("unknown CPU") : model) + ", " +
           std::to_string(cores) + " logical CPUs";
}

std::string load_average() {
    std::ifstream in("/proc/loadavg");
    std::string a, b, c;
    in >> a >> b >> c;
    return a + " " + b + " " + c;
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

}  // namespace

int main(int argc, char** argv) {
    Options opt;
    std::string command = "bench_raycast";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "bench_raycast: %s needs a value\n", a.c_str());
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--spd")
            opt.spd = next();
        else if (a == "--cornell")
            opt.cornell = next();
        else if (a == "--out")
            opt.out = next();
        else if (a == "--res")
            opt.res = std::stoi(next());
        else if (a == "--repeat")
            opt.repeat = std::stoi(next());
        else if (a == "--segments")
            opt.segments = std::stoi(next());
        else if (a == "--preset")
            opt.preset = parse_in(kKdPresetNames, next()).value_or(KdPreset::Default);
        else if (a == "--threads") {
            opt.threads.clear();
            std::stringstream ss(next());
            std::string t;
            while (std::getline(ss, t, ',')) opt.threads.push_back(std::stoi(t));
        } else {
            std::fprintf(stderr, "bench_raycast: unknown option %s\n", a.c_str());
            return 2;
        }
    }
    const std::string load_before = load_average();
    const Stopwatch wall;

    std::vector<Row> primary, occlusion;
    std::vector<BuildRow> builds;
    auto build_both = [&](const std::string& name, const Geometry& g, int threads,
                          std::unique_ptr<KdTree>& tree,
                          std::unique_ptr<EmbreeScene>& embree) {
        const Stopwatch clock;
        tree = std::make_unique<KdTree>(g, params_for(opt.preset));
        BuildRow b;
        b.kd_seconds = clock.seconds();
        embree = std::make_unique<EmbreeScene>(g);
        b.scene = name;
        b.prims = g.size();
        b.threads = threads;
        b.embree_commit = embree->commit_seconds();
        b.embree_setup = embree->setup_seconds();
        b.embree_tris = embree->triangle_count();
        builds.push_back(b);
    };

    // SPD scenes, primary rays.
    const char* spd_names[] = {"balls", "gears",  "lattice", "mount",
                               "rings", "teapot", "tetra",   "tree"};
    bool have_spd = fs::exists(opt.spd);
    if (!have_spd) std::fprintf(stderr, "no SPD folder %s: skipping\n", opt.spd.c_str());
    for (const char* name : spd_names) {
        if (!have_spd) break;
        const fs::path file = opt.spd / (std::string(name) + ".nff");
        if (!fs::exists(file)) continue;
        const Scene scene = load_scene(file);
        if (!scene.camera) continue;
        const std::vector<Ray> rays = primary_rays(*scene.camera, opt.res);
        for (int threads : opt.threads) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                      threads);
            std::unique_ptr<KdTree> tree;
            std::unique_ptr<EmbreeScene> embree;
            build_both(name, scene.geometry, threads, tree, embree);
            primary.push_back(bench_closest(name, scene.geometry, *tree, *embree, rays,
                                            threads, opt.repeat));
            std::fprintf(
                stderr,
                "%-8s %d thr: hier %.2f rope %.2f E1 %.2f E16 %.2f E1M %.2f Mrays/s\n",
                name, threads, primary.back().mrays["hierarchical"],
                primary.back().mrays["rope"], primary.back().mrays["embree_1"],
                primary.back().mrays["embree_16"], primary.back().mrays["embree_1M"]);
        }
    }

    // Cornell box, surface-to-surface occlusion.
    if (fs::exists(opt.cornell)) {
        const Scene scene = load_scene(opt.cornell);
        std::vector<Ray> segs;
        std::vector<IgnorePrims> ignore;
        surface_segments(scene.geometry, opt.segments, segs, ignore);
        for (int threads : opt.threads) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                                      threads);
            std::unique_ptr<KdTree> tree;
            std::unique_ptr<EmbreeScene> embree;
            build_both("cornell-box", scene.geometry, threads, tree, embree);
            occlusion.push_back(bench_occlusion("cornell-box", scene.geometry, *tree,
                                                *embree, segs, ignore, threads,
                                                opt.repeat));
            std::fprintf(
                stderr,
                "cornell  %d thr: hier %.2f rope %.2f E1 %.2f E16 %.2f E1M %.2f "
                "Mrays/s\n",
                threads, occlusion.back().mrays["hierarchical"],
                occlusion.back().mrays["rope"], occlusion.back().mrays["embree_1"],
                occlusion.back().mrays["embree_16"], occlusion.back().mrays["embree_1M"]);
        }
    } else {
        std::fprintf(stderr, "no Cornell box at %s: skipping\n", opt.cornell.c_str());
    }
    const double total_seconds = wall.seconds();
    const std::string load_after = load_average();

    // Report.
    std::ostringstream md;
    md << "# Ray-casting throughput: kd-tree traversals against Embree\n\n"
       << "Written by `bench/raycast.cpp`. Command (from the repository root, Release "
          "build):\n\n```\n"
       << command << "\n```\n\n"
       << "- CPU: " << cpu_line() << "\n"
       << "- kd-tree preset: `" << name_in(kKdPresetNames, opt.preset)
       << "`; Embree 3, RTC_BUILD_QUALITY_MEDIUM, robust flag, through "
          "`lcts::EmbreeScene`\n"
       << "- Best of " << opt.repeat << " runs per cell; rays generated beforehand; "
       << "work split in chunks of 256 rays on the TBB pool\n"
       << "- Load average before / after the run: " << load_before << " / " << load_after
       << " (a load near 0 means an idle machine; under load the absolute figures drop, "
          "ratios within one row stay the meaningful part)\n"
       << "- Whole run: " << fmt("%.0f", total_seconds) << " s\n\n";

    auto table = [&](const std::vector<Row>& rows, const char* what) {
        md << "| scene | prims | threads | hierarchical | rope | Embree 1 | Embree 16 | "
              "Embree 1M | hier / E1 | rope / E1 |\n"
           << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
        for (const Row& r : rows) {
            const double e1 = r.mrays.at("embree_1");
            md << "| " << r.scene << " | " << r.prims << " | " << r.threads;
            for (const std::string& m : kClosestMethods)
                md << " | " << fmt("%.2f", r.mrays.at(m));
            md << " | " << fmt("%.2f", r.mrays.at("hierarchical") / e1) << " | "
               << fmt("%.2f", r.mrays.at("rope") / e1) << " |\n";
        }
        md << "\n" << what << "\n\n";
    };
    if (!primary.empty()) {
        md << "## SPD scenes, primary rays at " << opt.res << "², Mrays/s\n\n";
        table(primary,
              "Embree 1 = `rtcIntersect1` per ray (incoherent context); Embree 16 = "
              "`rtcIntersect16` on 4×4 pixel squares, coherent flag; Embree 1M = "
              "`rtcIntersect1M` on 16×16 tiles, coherent flag.");
    }
    if (!occlusion.empty()) {
        md << "## Cornell box, random surface-to-surface segments (occlusion), "
              "Mrays/s\n\n"
           << occlusion.front().hits.at("hierarchical") << " of " << opt.segments
           << " segments are blocked (the two end patches ignored).\n\n";
        table(occlusion,
              "Occlusion with the two end patches ignored: `any_hit` / `any_hit_rope` "
              "against `rtcOccluded1` / `rtcOccluded16` (groups of 16 consecutive "
              "segments, no coherence) / `rtcOccluded1M`.");
    }
    if (!builds.empty()) {
        md << "## Build: kd-tree against Embree's commit, seconds\n\n"
           << "| scene | prims | Embree triangles | threads | kd build | Embree commit | "
              "Embree setup | kd / commit |\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
        for (const BuildRow& b : builds)
            md << "| " << b.scene << " | " << b.prims << " | " << b.embree_tris << " | "
               << b.threads << " | " << fmt("%.4f", b.kd_seconds) << " | "
               << fmt("%.4f", b.embree_commit) << " | " << fmt("%.4f", b.embree_setup)
               << " | " << fmt("%.1f", b.kd_seconds / b.embree_commit) << " |\n";
        md << "\nEmbree setup = ear-clipping polygons and filling Embree's buffers "
              "(not part of the commit).\n\n";
    }

    // Goals.
    md << "## Goals\n\n";
    int met = 0, total = 0;
    std::string missed;
    for (const Row& r : primary) {
        if (r.threads != 1) continue;
        ++total;
        const double ratio = r.mrays.at("hierarchical") / r.mrays.at("embree_1");
        if (ratio >= 0.5)
            ++met;
        else
            missed += " " + r.scene + " (" + fmt("%.2f", ratio) + ")";
    }
    md << "- Single-ray kd traversal (hierarchical) >= 0.5× Embree `rtcIntersect1` on "
          "SPD "
          "primary rays, 1 thread: met on "
       << met << " of " << total << " scenes"
       << (missed.empty() ? "." : "; not met on" + missed + ".") << "\n";
    int bmet = 0, btotal = 0;
    std::string bmissed;
    for (const BuildRow& b : builds) {
        if (b.threads != 1) continue;
        ++btotal;
        const double ratio = b.kd_seconds / b.embree_commit;
        if (ratio <= 10.0)
            ++bmet;
        else
            bmissed += " " + b.scene + " (" + fmt("%.0f", ratio) + "×)";
    }
    md << "- kd-tree build <= 10× Embree commit, 1 thread: met on " << bmet << " of "
       << btotal << " scenes" << (bmissed.empty() ? "." : "; not met on" + bmissed + ".")
       << "\n";

    // A hand-written "## Discussion" section of an earlier report is kept.
    {
        std::ifstream old(opt.out);
        std::stringstream text;
        text << old.rdbuf();
        const std::string prev = text.str();
        const std::size_t at = prev.find("\n## Discussion");
        if (at != std::string::npos) md << prev.substr(at);
    }

    try {
        write_file_atomically(opt.out, md.str());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_raycast: %s\n", e.what());
        return 1;
    }
    std::printf("%s", md.str().c_str());
    std::fprintf(stderr, "wrote %s\n", opt.out.c_str());
    return 0;
}
