// Reproduces Tables 1–3 and Figure 8 of Havran & Bittner 2000 (LCTS) on the eight
// SPD scenes and writes them, beside the paper's numbers, as Markdown.
//
//   bench_paper_tables [--spd DIR] [--out DIR] [--res N] [--res-high N]
//                      [--teapot-max N] [--threads N] [--preset paper|default|both]
//
// DIR defaults: --spd ../shared/data/spd, --out docs/results. Table 2 is at
// --res (1024) and, for the paper preset, η again at --res-high (4096; 0 skips
// it); Table 3 runs teapot from 256² to --teapot-max (4096). Times are wall
// clock of the ray shooting only (LCTS construction included, shading excluded).

#include <tbb/global_control.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/render/lcts_render.h"
#include "lcts/render/render.h"
#include "lcts/scene/load.h"
#include "lcts/visibility/embree_scene.h"

using namespace lcts;

namespace {

const char* kScenes[] = {"balls", "gears",  "lattice", "mount",
                         "rings", "teapot", "tetra",   "tree"};
// The kd methods first (the plot draws them), then Embree as one coherent
// rtcIntersect1M stream per 16×16 block and as one rtcIntersect1 call per ray.
const char* kMethods[] = {"hierarchical", "rope",     "slcts-1d", "hlcts-1d",
                          "slcts-2d",     "hlcts-2d", "embree",   "embree-1"};
constexpr int kKdMethods = 6;

// The paper's Table 2 (scenes in kScenes order; fluid omitted).
struct PaperRow {
    double tspr[8], alpha[8], eta1024[8], eta4096[8], gamma[8];
};
const double kPaperIsect[8] = {7.40, 4.07, 8.75, 3.52, 10.9, 2.96, 1.44, 6.49};
const int kPaperLeaves[8] = {5253, 13830, 25689, 8554, 12924, 2387, 2972, 3426};
const int kPaperObjects[8] = {7382, 9345, 8281, 8196, 8392, 9264, 4096, 8191};
const std::map<std::string, PaperRow> kPaper = {
    {"hierarchical",
     {{30.4, 16.6, 49.9, 30.7, 41.3, 22.2, 13.7, 23.2},
      {1, 1, 1, 1, 1, 1, 1, 1},
      {1, 1, 1, 1, 1, 1, 1, 1},
      {1, 1, 1, 1, 1, 1, 1, 1},
      {0, 0, 0, 0, 0, 0, 0, 0}}},
    {"rope",
     {{26.2, 15.6, 19.1, 26.8, 34.2, 19.0, 11.6, 16.9},
      {0.862, 0.940, 0.383, 0.873, 0.828, 0.856, 0.847, 0.728},
      {1.04, 1.00, 0.918, 1.03, 1.12, 1.06, 1.16, 1.03},
      {1.02, 1.00, 0.913, 1.02, 1.01, 1.06, 1.15, 1.02},
      {0, 0, 0, 0, 0, 0, 0, 0}}},
    {"slcts-1d",
     {{13.2, 7.13, 11.6, 11.9, 15.7, 8.46, 5.70, 9.83},
      {0.434, 0.430, 0.234, 0.388, 0.380, 0.381, 0.416, 0.424},
      {0.958, 0.990, 0.812, 0.853, 0.999, 0.925, 1.16, 0.988},
      {0.846, 0.977, 0.785, 0.787, 0.947, 0.871, 0.987, 0.947},
      {0.964, 0.871, 0.999, 0.938, 0.981, 0.833, 0.560, 0.999}}},
    {"hlcts-1d",
     {{10.1, 5.58, 13.8, 8.52, 11.0, 6.35, 4.65, 7.66},
      {0.332, 0.336, 0.277, 0.278, 0.266, 0.286, 0.339, 0.33},
      {0.958, 0.998, 0.872, 0.913, 0.960, 0.929, 0.990, 0.970},
      {0.820, 0.972, 0.775, 0.752, 0.868, 0.816, 0.851, 0.895},
      {0, 0, 0, 0, 0, 0, 0, 0}}},
    {"slcts-2d",
     {{12.4, 6.46, 10.8, 10.7, 13.8, 7.73, 5.45, 9.13},
      {0.408, 0.389, 0.216, 0.349, 0.334, 0.348, 0.398, 0.394},
      {0.819, 0.971, 0.768, 0.772, 0.949, 0.846, 0.97, 0.939},
      {0.749, 0.956, 0.730, 0.691, 0.890, 0.796, 0.892, 0.896},
      {0.919, 0.780, 0.999, 0.916, 0.971, 0.798, 0.525, 0.990}}},
    {"hlcts-2d",
     {{11.3, 6.37, 14.8, 9.35, 12.7, 7.31, 5.32, 8.61},
      {0.372, 0.384, 0.297, 0.305, 0.308, 0.329, 0.388, 0.371},
      {0.887, 0.987, 0.846, 0.805, 0.921, 0.838, 0.846, 0.903},
      {0.800, 0.964, 0.782, 0.691, 0.857, 0.751, 0.719, 0.855},
      {0, 0, 0, 0, 0, 0, 0, 0}}},
};
// Table 3 (teapot): α and η per resolution 256..4096.
const std::map<std::string, std::vector<double>> kPaperT3Alpha = {
    {"rope", {0.855, 0.856, 0.856, 0.856, 0.856}},
    {"slcts-1d", {0.516, 0.445, 0.381, 0.329, 0.289}},
    {"hlcts-1d", {0.484, 0.374, 0.286, 0.221, 0.177}},
    {"slcts-2d", {0.525, 0.435, 0.348, 0.274, 0.213}},
    {"hlcts-2d", {0.561, 0.437, 0.329, 0.244, 0.184}}};
const std::map<std::string, std::vector<double>> kPaperT3Eta = {
    {"rope", {1.080, 1.066, 1.064, 1.060, 1.057}},
    {"slcts-1d", {1.010, 0.959, 0.924, 0.889, 0.871}},
    {"hlcts-1d", {1.065, 0.990, 0.929, 0.868, 0.815}},
    {"slcts-2d", {0.930, 0.883, 0.846, 0.809, 0.796}},
    {"hlcts-2d", {0.969, 0.90, 0.838, 0.784, 0.751}}};

struct Run {
    double tspr = 0, isect = 0, seconds = 0, gamma = 0;
    double build_seconds = 0;  ///< LCTS construction (part of `seconds`)
    std::uint64_t mism = 0, built = 0;
    bool counters = true;
};

Run run_method(const Scene& scene, const KdTree& tree, const EmbreeScene* embree,
               const std::string& m, int res, Image* image, Image* coherence) {
    Camera cam = *scene.camera;
    RenderSettings rs;
    rs.resolution = res;
    Run out;
    std::unique_ptr<BlockTracer> tracer;
    LctsTracer* lt = nullptr;
    if (m == "embree-1") {
        tracer = make_embree_tracer(*embree, EmbreePath::Single);
    } else if (m == "hierarchical" || m == "rope" || m == "embree") {
        RenderAccel acc;
        acc.kd = &tree;
        acc.embree = embree;
        tracer = make_tracer(*parse_render_method(m), scene.geometry, acc);
    } else {
        LctsRenderOptions o;
        o.scheme = m == "slcts-1d"   ? LctsScheme::Slcts1D
                   : m == "slcts-2d" ? LctsScheme::Slcts2D
                   : m == "hlcts-1d" ? LctsScheme::Hlcts1D
                                     : LctsScheme::Hlcts2D;
        auto t = std::make_unique<LctsTracer>(tree, o, res);
        rs.block_size = LctsTracer::preferred_block_size(o.scheme, o.window);
        lt = t.get();
        tracer = std::move(t);
    }
    const RenderResult r = render(scene, cam, rs, *tracer);
    const double n = double(r.stats.rays);
    out.counters = r.stats.has_counters;
    out.tspr = double(r.stats.counters.steps) / n;
    out.isect = double(r.stats.counters.intersections) / n;
    out.seconds = r.stats.seconds_ray_shooting;
    if (lt) {
        out.gamma = lt->stats().gamma();
        out.build_seconds = lt->stats().seconds;
        out.built = lt->stats().built;
        if (coherence) *coherence = lt->coherence_image(r.image);
    }
    if (image) *image = r.image;
    return out;
}

std::string f3(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

}  // namespace

int main(int argc, char** argv) {
    std::filesystem::path spd = "../shared/data/spd", out = "docs/results";
    int res = 1024, res_high = 4096, teapot_max = 4096, threads = 1;
    std::string presets = "both";
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i], v = argv[i + 1];
        if (a == "--spd")
            spd = v;
        else if (a == "--out")
            out = v;
        else if (a == "--res")
            res = std::atoi(v.c_str());
        else if (a == "--res-high")
            res_high = std::atoi(v.c_str());
        else if (a == "--teapot-max")
            teapot_max = std::atoi(v.c_str());
        else if (a == "--threads")
            threads = std::atoi(v.c_str());
        else if (a == "--preset")
            presets = v;
        else {
            std::fprintf(stderr, "unknown option %s\n", a.c_str());
            return 2;
        }
    }
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    std::filesystem::create_directories(out);
    std::ostringstream md;
    md << "# LCTS ray casting: the paper's Tables 1–3 and Figure 8, reproduced\n\n"
       << "Generated by `bench_paper_tables` (" << res << "² primary rays, " << threads
       << " thread(s), own camera of each SPD scene). Each cell: **ours** / paper. "
       << "α = traversal steps relative to hierarchical, η = ray-shooting time "
       << "relative to hierarchical (LCTS construction included), γ = share of "
       << "LCTSs with ≥ 1 leaf. Times are wall clock on a 2-core machine, one run per "
       << "cell, so η carries run-to-run noise (other jobs on the machine inflate it); α "
       << "and TSPR are exact counts.\n\n";
    std::vector<KdPreset> ps;
    if (presets != "default") ps.push_back(KdPreset::Paper);
    if (presets != "paper") ps.push_back(KdPreset::Default);
    for (KdPreset preset : ps) {
        const std::string pname(name_in(kKdPresetNames, preset));
        std::map<std::string, std::vector<Run>> runs, runs_high;
        const bool high = pname == "paper" && res_high > 0;
        std::vector<std::uint32_t> leaves, objects;
        std::vector<std::string> types;
        for (int s = 0; s < 8; ++s) {
            const Scene scene = load_scene(spd / (std::string(kScenes[s]) + ".nff"));
            const KdTree tree(scene.geometry, params_for(preset));
            const EmbreeScene embree(scene.geometry);
            leaves.push_back(tree.stats().leaves);
            objects.push_back(scene.geometry.size());
            int cnt[5] = {0, 0, 0, 0, 0};
            for (std::uint32_t p = 0; p < scene.geometry.size(); ++p)
                ++cnt[int(scene.geometry.type(p))];
            types.push_back(std::to_string(cnt[3]) + " s, " + std::to_string(cnt[1]) +
                            " p, " + std::to_string(cnt[2]) + " pp, " +
                            std::to_string(cnt[4]) + " c, " + std::to_string(cnt[0]) +
                            " t");
            for (const char* m : kMethods) {
                Image coh;
                const bool fig8 = pname == "paper" &&
                                  std::string(kScenes[s]) == "mount" &&
                                  std::string(m) == "slcts-2d";
                runs[m].push_back(run_method(scene, tree, &embree, m, res, nullptr,
                                             fig8 ? &coh : nullptr));
                if (fig8) write_png(out / "figure8-mount.png", coh);
                std::fprintf(stderr, "%s %s %s tspr %.2f %.3fs\n", pname.c_str(),
                             kScenes[s], m, runs[m].back().tspr, runs[m].back().seconds);
            }
            for (int mi = 0; high && mi < kKdMethods; ++mi) {
                const char* m = kMethods[mi];
                runs_high[m].push_back(
                    run_method(scene, tree, nullptr, m, res_high, nullptr, nullptr));
                std::fprintf(stderr, "%s %s %s at %d² %.3fs\n", pname.c_str(), kScenes[s],
                             m, res_high, runs_high[m].back().seconds);
            }
        }
        md << "## kd-tree preset `" << pname << "`\n\n### Table 1: scenes\n\n"
           << "| scene | objects (ours / paper) | by type (s sphere, p polygon, pp "
              "patch, "
              "c cone/cylinder, t triangle) | kd leaves (ours / paper) "
              "|\n|---|---|---|---|\n";
        for (int s = 0; s < 8; ++s)
            md << "| " << kScenes[s] << " | " << objects[s] << " / " << kPaperObjects[s]
               << " | " << types[s] << " | " << leaves[s] << " / " << kPaperLeaves[s]
               << " |\n";
        md << "\n### Table 2: primary rays at " << res << "²\n\n| method | figure |";
        for (const char* s : kScenes) md << " " << s << " |";
        md << " mean |\n|---|---|";
        for (int s = 0; s < 9; ++s) md << "---|";
        md << "\n| all | intersections/ray |";
        for (int s = 0; s < 8; ++s)
            md << " " << f3(runs["hierarchical"][s].isect) << " / " << kPaperIsect[s]
               << " |";
        md << " |\n";
        const auto& hier = runs["hierarchical"];
        for (const char* m : kMethods) {
            const auto& rr = runs[m];
            const bool has_paper = kPaper.count(m) > 0;
            auto row = [&](const char* label, auto ours, const double* paper) {
                md << "| " << m << " | " << label << " |";
                double sum = 0;
                for (int s = 0; s < 8; ++s) {
                    const double v = ours(s);
                    sum += v;
                    md << " **" << f3(v) << "**";
                    if (paper) md << " / " << f3(paper[s]);
                    md << " |";
                }
                md << " " << f3(sum / 8) << " |\n";
            };
            if (rr[0].counters) {
                row(
                    "TSPR", [&](int s) { return rr[s].tspr; },
                    has_paper ? kPaper.at(m).tspr : nullptr);
                row(
                    "α", [&](int s) { return rr[s].tspr / hier[s].tspr; },
                    has_paper ? kPaper.at(m).alpha : nullptr);
            }
            row(
                "τ [s]", [&](int s) { return rr[s].seconds; }, nullptr);
            row(
                "η", [&](int s) { return rr[s].seconds / hier[s].seconds; },
                has_paper ? kPaper.at(m).eta1024 : nullptr);
            if (high && has_paper && std::string(m) != "hierarchical") {
                const std::string label = "η at " + std::to_string(res_high) + "²";
                row(
                    label.c_str(),
                    [&](int s) {
                        return runs_high[m][s].seconds /
                               runs_high["hierarchical"][s].seconds;
                    },
                    kPaper.at(m).eta4096);
            }
            if (std::string(m).find("lcts") != std::string::npos) {
                row(
                    "LCTS build ÷ τ",
                    [&](int s) { return rr[s].build_seconds / rr[s].seconds; }, nullptr);
                row(
                    "Mrays/s ÷ rtcIntersect1",
                    [&](int s) { return runs["embree-1"][s].seconds / rr[s].seconds; },
                    nullptr);
                row(
                    "Mrays/s ÷ rtcIntersect1M",
                    [&](int s) { return runs["embree"][s].seconds / rr[s].seconds; },
                    nullptr);
            }
            if (std::string(m).find("slcts") != std::string::npos)
                row(
                    "γ", [&](int s) { return rr[s].gamma; }, kPaper.at(m).gamma);
        }
        // Goals of the reproduction, checked (not asserted)
        {
            const char* lm[] = {"slcts-1d", "hlcts-1d", "slcts-2d", "hlcts-2d"};
            md << "\n### Goals\n\n| method | scenes with α ≤ paper | worst α − paper α | "
                  "mean η | mean throughput ÷ rtcIntersect1 |\n|---|---|---|---|---|\n";
            double best_eta = 1e30;
            std::string best;
            for (const char* m : lm) {
                int ok = 0;
                double worst = -1e30, eta = 0, emb = 0;
                for (int s = 0; s < 8; ++s) {
                    const double a = runs[m][s].tspr / hier[s].tspr;
                    const double d = a - kPaper.at(m).alpha[s];
                    if (d <= 0) ++ok;
                    worst = std::max(worst, d);
                    eta += runs[m][s].seconds / hier[s].seconds / 8;
                    emb += runs["embree-1"][s].seconds / runs[m][s].seconds / 8;
                }
                if (eta < best_eta) {
                    best_eta = eta;
                    best = m;
                }
                md << "| " << m << " | " << ok << " of 8 | " << f3(worst) << " | "
                   << f3(eta) << " | " << f3(emb) << " |\n";
            }
            md << "\nBest mean η at " << res << "²: " << best << " with " << f3(best_eta)
               << " (goal ≤ 0.75; paper ≈ 0.87 for slcts-2d).\n";
            // Plot: α (top) and η (bottom) per scene, one bar per method
            const int W = 8 * 70 + 20, H = 420;
            Image plot(W, H, Vec3(1, 1, 1));
            const Vec3 col[] = {Vec3(0.5f, 0.5f, 0.5f), Vec3(0.9f, 0.6f, 0.1f),
                                Vec3(0.8f, 0.1f, 0.1f), Vec3(0.1f, 0.6f, 0.1f),
                                Vec3(0.1f, 0.3f, 0.9f), Vec3(0.6f, 0.1f, 0.7f)};
            for (int half = 0; half < 2; ++half) {
                const int y_base = half == 0 ? 200 : 410;
                const double vmax = half == 0 ? 1.0 : 3.0;
                for (int s = 0; s < 8; ++s)
                    for (int mi = 0; mi < 6; ++mi) {
                        const char* m = kMethods[mi];
                        const double v = half == 0 ? runs[m][s].tspr / hier[s].tspr
                                                   : runs[m][s].seconds / hier[s].seconds;
                        const int hpx = int(std::min(v / vmax, 1.0) * 180);
                        for (int y = y_base - hpx; y < y_base; ++y)
                            for (int x = 10 + s * 70 + mi * 10; x < 18 + s * 70 + mi * 10;
                                 ++x)
                                plot.at(x, y) = col[mi];
                    }
                // reference line at 1
                const int y1 = y_base - int(1.0 / vmax * 180);
                for (int x = 0; x < W; ++x) plot.at(x, y1) = Vec3(0, 0, 0);
            }
            write_png(out / ("alpha-eta-" + pname + ".png"), plot);
            md << "\n![α (top, 0–1) and η (bottom, 0–3; line at 1) per scene (balls … "
                  "tree), "
                  "bars: hierarchical, rope, slcts-1d, hlcts-1d, slcts-2d, "
                  "hlcts-2d](alpha-eta-"
               << pname << ".png)\n";
        }
        // Table 3: teapot by resolution
        if (pname == "paper") {
            md << "### Table 3: teapot by resolution (α, η: ours / paper)\n\n| method |";
            std::vector<int> rs;
            for (int r = 256; r <= teapot_max; r *= 2) rs.push_back(r);
            for (int r : rs) md << " " << r << "² |";
            md << "\n|---|";
            for (std::size_t i = 0; i < rs.size(); ++i) md << "---|";
            md << "\n";
            const Scene scene = load_scene(spd / "teapot.nff");
            const KdTree tree(scene.geometry, params_for(preset));
            std::map<std::string, std::vector<Run>> t3;
            for (int mi = 0; mi < kKdMethods; ++mi) {
                const char* m = kMethods[mi];
                for (int r : rs)
                    t3[m].push_back(
                        run_method(scene, tree, nullptr, m, r, nullptr, nullptr));
            }
            for (int mi = 1; mi < kKdMethods; ++mi) {
                const char* m = kMethods[mi];
                md << "| " << m << " |";
                for (std::size_t i = 0; i < rs.size(); ++i) {
                    const double a = t3[m][i].tspr / t3["hierarchical"][i].tspr;
                    const double e = t3[m][i].seconds / t3["hierarchical"][i].seconds;
                    md << " α **" << f3(a) << "** / " << f3(kPaperT3Alpha.at(m)[i])
                       << ", η **" << f3(e) << "** / " << f3(kPaperT3Eta.at(m)[i])
                       << " |";
                }
                md << "\n";
            }
            md << "\nHierarchical TSPR on teapot:";
            for (std::size_t i = 0; i < rs.size(); ++i)
                md << " " << rs[i] << "²: " << f3(t3["hierarchical"][i].tspr);
            md << ".\n\n";
            double best_alpha = 1e30;
            std::string best;
            for (int mi = 2; mi < kKdMethods; ++mi) {
                const char* m = kMethods[mi];
                const double al = t3[m].back().tspr / t3["hierarchical"].back().tspr;
                if (al < best_alpha) best_alpha = al, best = m;
            }
            md << "Lowest α at " << rs.back() << "²: " << best << " with "
               << f3(best_alpha) << " (goal at 4096²: ≤ 0.15; paper 0.177 for "
               << "hlcts-1d).\n\n";
        }
    }
    md << "\n## Where we fall short, and why\n\n- **α above the paper's.** Our "
          "`paper`-preset trees differ from the paper's (Table 1) and our hierarchical "
          "TSPR is already lower than the paper's on most scenes, so there are fewer "
          "steps to save. More importantly our cuts stop wherever a boundary-ray "
          "decision lies within the traversal tolerance plus a floating-point margin of "
          "a split plane (the black lines in Figure 8), and only descend where every "
          "boundary ray's entry and exit are provably on one side of a split: agreeing "
          "decisions alone would let inner rays of the frustum differ. That is the price "
          "of returning exactly what TA_B^rec returns; γ (share of LCTSs with a leaf) is "
          "accordingly below the paper's.\n- **η above 1.** The rows `LCTS build ÷ τ` "
          "are the measured profile: the share of ray-shooting time spent constructing "
          "LCTSs (constrained DFS over 2–4 traversal trees with per-node range checks, "
          "recording the boundary rays). The rest is traversal from the cut, which saves "
          "the steps α shows but computes entry/exit points per entry; on a current CPU "
          "a TA_B^rec step costs a few nanoseconds (on the paper's R10000 far more), so "
          "the steps saved do not repay the construction. τ and η are wall clock, one run "
          "per cell; α and TSPR are exact counts.\n- **Embree** (rtcIntersect1 per ray, or rtcIntersect1M per "
          "16×16 block) is faster than every kd method here: see the `Mrays/s ÷` rows.\n"
          "- **Resolutions.** η at 4096² and Table 3 up to 4096² are measured for the "
          "`paper` preset (full images, every pixel); the `default` preset is measured "
          "at 1024² only.\n\n";
    md << "![Figure 8: SLCTS-2D coherence on mount](figure8-mount.png)\n\n"
       << "Figure 8 colours: white sampling pixels, red a common sequence with ≥ 1 "
          "leaf, green termination object, blue known to hit nothing, black no LCTS.\n";
    std::ofstream(out / "paper-tables.md") << md.str();
    return 0;
}
