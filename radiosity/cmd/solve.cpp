// `radiosity solve [SCENE] [-o OUT.vtp] [--stats OUT.json] [--image OUT.png]
// [--links OUT.links.vtp] [--visibility kd|embree|rope|shaft|hlcts] [--eps E]
// [--receiver-variation R] [--source-variation S] [--min-area A] [--rays N] [--threads N]
// [--quiet]`: hierarchical radiosity, written as .vtp, JSON, PNG.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/error.h"
#include "lcts/scene/load.h"
#include "lcts/util/atomic_file.h"
#include "lcts/util/threads.h"
#include "lcts/util/timer.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/enum_option.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/picture.h"
#include "radiosity/solver.h"
#include "radiosity/stats_json.h"
#include "radiosity/vtp_writer.h"

namespace radiosity::cmd {
namespace {

struct SolveOptions {
    std::string scene = "scenes/cornell-box.obj";
    std::string output, stats, image, links;
    int resolution = 0;
    bool quiet = false;
    SolverParams params;  ///< bound straight to the solver options
};

std::filesystem::path or_default(const std::string& given, const std::string& stem,
                                 const char* ext) {
    if (!given.empty()) return given;
    return std::filesystem::path("out") / (stem + ext);
}

// A check for finite numbers greater than 0, or from 0 on with `zero_allowed`
// (CLI11's number checks let "nan" through).
CLI::Validator finite_number(bool zero_allowed) {
    return CLI::Validator(
        [zero_allowed](const std::string& text) -> std::string {
            double v = 0.0;
            std::size_t used = 0;
            try {
                v = std::stod(text, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            const bool ok = used == text.size() && std::isfinite(v) &&
                            (v > 0.0 || (zero_allowed && v == 0.0));
            if (ok) return {};
            return "must be a finite number " +
                   std::string(zero_allowed ? ">= 0" : "> 0") + ", not '" + text + "'";
        },
        zero_allowed ? "NUMBER>=0" : "NUMBER>0");
}

void run_solve(const SolveOptions& opt) {
    const lcts::Stopwatch total;
    if (!std::filesystem::exists(opt.scene))
        throw lcts::InputError(
            opt.scene, 0,
            "scene file not found (the default scenes/cornell-box.obj is looked up "
            "relative to the current directory: run from the project root or give "
            "a scene path)");
    const lcts::Scene scene = lcts::load_scene(opt.scene);
    const std::string stem = std::filesystem::path(opt.scene).stem().string();
    const std::filesystem::path vtp = or_default(opt.output, stem, ".vtp");
    const std::filesystem::path json = or_default(opt.stats, stem, ".json");
    const std::filesystem::path png = or_default(opt.image, stem, ".png");

    SolverParams params = opt.params;
    params.progress = !opt.quiet;
    params.keep_link_details = !opt.links.empty();

    lcts::Stopwatch clock;
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    const double tree_seconds = clock.seconds();
    Solution sol = solve(scene, params, &tree);
    sol.stats.seconds_setup += tree_seconds;

    clock.restart();
    const LeafMesh mesh = build_leaf_mesh(sol);
    write_vtp(vtp, sol, mesh, scene.camera);
    if (!opt.links.empty()) write_links_vtp(opt.links, sol);
    const lcts::Image img = render_solution(scene, sol, mesh, tree, opt.resolution);
    write_png_atomically(png, img);
    const double out_seconds = clock.seconds();
    const nlohmann::json stats =
        stats_json(scene, sol, params, out_seconds, total.seconds());
    lcts::write_file_atomically(json, [&](const std::filesystem::path& tmp) {
        std::ofstream f(tmp);
        f << stats.dump(2) << '\n';
        if (!f) throw std::runtime_error("cannot write " + json.string());
    });

    const SolveStats& st = sol.stats;
    std::printf(
        "%s: %zu elements, %zu links, %d refinement rounds, %d iterations, %llu "
        "visibility rays (%s), %.2f s\n",
        opt.scene.c_str(), st.leaves, st.links, st.refinement_rounds, st.iterations,
        static_cast<unsigned long long>(st.visibility.rays),
        std::string(lcts::method_name(params.visibility)).c_str(), total.seconds());
    std::printf("wrote %s\nwrote %s\nwrote %s\n", vtp.string().c_str(),
                json.string().c_str(), png.string().c_str());
    if (!opt.links.empty()) std::printf("wrote %s\n", opt.links.c_str());
}

}  // namespace

void add_solve_command(CLI::App& app) {
    auto opt = std::make_shared<SolveOptions>();
    CLI::App* sub = app.add_subcommand(
        "solve", "Hierarchical radiosity solution of a scene (.vtp, stats JSON, PNG)");
    sub->add_option("scene", opt->scene, "Scene file (.obj, .nff, .ply)")
        ->capture_default_str();
    sub->add_option("-o,--output", opt->output, "Leaf mesh (default out/<scene>.vtp)");
    sub->add_option("--stats", opt->stats, "Statistics JSON (default out/<scene>.json)");
    sub->add_option("--image", opt->image, "Picture (default out/<scene>.png)");
    sub->add_option(
        "--links", opt->links,
        "Also write the links as .vtp lines, with the hlcts cut cells or shaft "
        "candidates of each link");
    SolverParams& p = opt->params;
    add_enum_option(sub, "--visibility", p.visibility, lcts::kVisibilityMethodNames,
                    "Visibility oracle");
    sub->add_option("--eps", p.eps, "BF refinement threshold (relative to emitted power)")
        ->check(finite_number(false))
        ->capture_default_str();
    sub->add_option("--receiver-variation", p.receiver_variation,
                    "Also refine a link's receiver while the link's transport varies "
                    "over it by more than this fraction of its radiosity (0: off)")
        ->check(finite_number(true))
        ->capture_default_str();
    sub->add_option("--source-variation", p.source_variation,
                    "Also refine a link's source while its radiosity range could move "
                    "the receiver's by more than this fraction (0: off)")
        ->check(finite_number(true))
        ->capture_default_str();
    sub->add_option("--min-area", p.min_area,
                    "Minimum element area relative to the scene's total area")
        ->check(finite_number(false))
        ->capture_default_str();
    sub->add_option("--rays", p.rays, "Visibility segments per link")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    sub->add_option("--threads", p.threads, "Threads (0: all)")
        ->check(CLI::Range(0, 1024));
    sub->add_option("--resolution", opt->resolution,
                    "Picture resolution (default: the scene camera's)")
        ->check(CLI::Range(1, 8192));
    sub->add_flag("-q,--quiet", opt->quiet, "No progress bars");
    sub->callback(
        [opt] { lcts::with_threads(opt->params.threads, [&] { run_solve(*opt); }); });
}

}  // namespace radiosity::cmd
