// `radiosity solve [SCENE...] [--strict] [--light NAME=R,G,B] [--two-sided] [-o OUT.vtp]
// [--stats OUT.json] [--image OUT.png|OUT.exr]
// [--links OUT.links.vtp] [--visibility kd|embree|rope|shaft|hlcts] [--eps E]
// [--receiver-variation R] [--source-variation S] [--min-area A] [--rays N] [--threads N]
// [--clustering auto|on|off] [--quiet]`: hierarchical radiosity, written as .vtp, JSON,
// PNG or OpenEXR.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/error.h"
#include "lcts/scene/load.h"
#include "lcts/util/memory.h"
#include "lcts/util/output_files.h"
#include "lcts/util/threads.h"
#include "lcts/util/timer.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/enum_option.h"
#include "radiosity/cmd/scene_input.h"
#include "radiosity/cmd/validators.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/orientation_warnings.h"
#include "radiosity/picture.h"
#include "radiosity/solver.h"
#include "radiosity/stats_json.h"
#include "radiosity/vtp_writer.h"

namespace radiosity::cmd {
namespace {

struct SolveOptions {
    SceneInput input;  ///< scene files (none: the built-in Cornell box) and their options
    // Outputs asked for; when none is, the defaults out/<scene>.{vtp,json,png}.
    std::optional<std::string> output, stats, image, links;
    int resolution = 0;
    bool quiet = false;
    std::optional<std::string> max_memory;  ///< none: lcts::default_memory_budget()
    SolverParams params;                    ///< bound straight to the solver options
};

// The files a solve writes: those asked for, or the documented defaults of a
// run that asks for none.
struct SolveOutputs {
    std::optional<std::filesystem::path> vtp, json, png, links;

    std::vector<lcts::OutputPath> paths() const {
        std::vector<lcts::OutputPath> out;
        if (vtp) out.push_back({"-o", *vtp});
        if (json) out.push_back({"--stats", *json});
        if (png) out.push_back({"--image", *png});
        if (links) out.push_back({"--links", *links});
        return out;
    }
};

SolveOutputs outputs_of(const SolveOptions& opt) {
    SolveOutputs o;
    if (!opt.output && !opt.stats && !opt.image && !opt.links) {
        const std::filesystem::path dir = "out";
        const std::string stem = input_stem(opt.input);
        o.vtp = dir / (stem + ".vtp");
        o.json = dir / (stem + ".json");
        o.png = dir / (stem + ".png");
        return o;
    }
    if (opt.output) o.vtp = *opt.output;
    if (opt.stats) o.json = *opt.stats;
    if (opt.image) o.png = *opt.image;
    if (opt.links) o.links = *opt.links;
    return o;
}

void run_solve(const SolveOptions& opt) {
    const lcts::Stopwatch total;
    // Every output checked before any work, so that bad paths fail at once.
    const SolveOutputs outputs = outputs_of(opt);
    lcts::check_output_paths(outputs.paths(), std::vector<std::filesystem::path>(
                                                  opt.input.files.begin(),
                                                  opt.input.files.end()));
    if (!opt.quiet)
        std::fprintf(stderr, "loading %s\n",
                     opt.input.files.empty() ? "the built-in Cornell box"
                                             : opt.input.files[0].c_str());
    RunSeconds seconds;
    lcts::Stopwatch clock;
    const lcts::Scene scene = load_input(opt.input);
    seconds.load = clock.seconds();
    std::vector<std::string> warnings = repair_warnings(scene);
    for (const std::string& w : warnings)
        std::fprintf(stderr, "radiosity: warning: %s\n", w.c_str());

    SolverParams params = opt.params;
    params.progress = !opt.quiet;
    params.keep_link_details = outputs.links.has_value();
    params.max_memory = opt.max_memory ? lcts::parse_memory_size(*opt.max_memory)
                                       : lcts::default_memory_budget();

    clock.restart();
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    const double tree_seconds = clock.seconds();
    Solution sol = solve(scene, params, &tree);
    sol.stats.seconds_setup += tree_seconds;
    clock.restart();
    for (const std::string& w : orientation_warnings(scene, sol, tree)) {
        std::fprintf(stderr, "radiosity: warning: %s\n", w.c_str());
        warnings.push_back(w);
    }
    seconds.checks = clock.seconds();

    // All outputs are staged and committed together: a failure leaves every
    // earlier file as it was.
    clock.restart();
    lcts::OutputFiles files;
    const LeafMesh mesh = build_leaf_mesh(sol);
    if (outputs.vtp) files.stage(*outputs.vtp, solution_vtp(scene, sol, mesh));
    if (outputs.links) files.stage(*outputs.links, links_vtp(sol));
    if (outputs.png)
        files.stage(*outputs.png,
                    picture_file(*outputs.png, scene, sol, mesh, tree, opt.resolution));
    if (outputs.json) {
        seconds.output = clock.seconds();
        seconds.total = total.seconds();
        nlohmann::json stats = stats_json(scene, sol, params, seconds, command_line());
        stats["warnings"] = warnings;
        files.stage(*outputs.json, stats.dump(2) + "\n");
    }
    files.commit();

    const SolveStats& st = sol.stats;
    if (st.budget_reached)
        std::fprintf(stderr,
                     "radiosity: warning: refinement stopped at the memory budget of %s "
                     "(--max-memory): the solution is coarser than --eps asks for\n",
                     lcts::readable_bytes(params.max_memory).c_str());
    std::printf(
        "%s: %zu elements, %zu links, %d refinement rounds, %d iterations, %llu "
        "visibility rays (%s), %.2f s\n",
        scene.source.c_str(), st.leaves, st.links, st.refinement_rounds, st.iterations,
        static_cast<unsigned long long>(st.visibility.rays),
        std::string(lcts::method_name(params.visibility)).c_str(), total.seconds());
    for (const lcts::OutputPath& o : outputs.paths())
        std::printf("wrote %s\n", o.path.string().c_str());
}

}  // namespace

void add_solve_command(CLI::App& app) {
    auto opt = std::make_shared<SolveOptions>();
    CLI::App* sub = app.add_subcommand(
        "solve", "Hierarchical radiosity solution of a scene (.vtp, stats JSON, PNG)");
    add_scene_input_options(sub, opt->input, true, true);
    sub->add_option("-o,--output", opt->output,
                    "Leaf mesh (.vtp). Without any of -o, --stats, --image and --links "
                    "the solve writes out/<scene>.vtp, .json and .png");
    sub->add_option("--stats", opt->stats, "Statistics JSON");
    sub->add_option("--image", opt->image,
                    "Picture: PNG (exposed, sRGB), or linear radiance in OpenEXR when "
                    "the name ends in .exr");
    sub->add_option(
        "--links", opt->links,
        "Also write the links as .vtp lines, with the hlcts cut cells or shaft "
        "candidates of each link");
    SolverParams& p = opt->params;
    add_enum_option(sub, "--visibility", p.visibility, lcts::kVisibilityMethodNames,
                    "Visibility oracle; all answer alike. hlcts (the default) is the "
                    "fastest exact one in most scenes at 16 and 64 rays, shaft in the "
                    "Cornell box and the smallest room from 64 rays on "
                    "(docs/results/visibility.md)");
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
    add_enum_option(
        sub, "--clustering", p.clustering, kClusteringNames,
        "Volume clustering: cluster links refined from one root link instead of "
        "linking every pair of facing patches (auto: from " +
            std::to_string(kClusteringFromPatches) + " patches on)");
    sub->add_option("--threads", p.threads, "Threads (0: all)")
        ->check(CLI::Range(0, 1024));
    sub->add_option("--resolution", opt->resolution,
                    "Picture resolution (default: the scene camera's)")
        ->check(CLI::Range(1, 8192));
    sub->add_option("--max-memory", opt->max_memory,
                    "Memory budget, e.g. 512M or 4G (default: half the available "
                    "memory): refinement stops before exceeding it, and a scene whose "
                    "top-level links alone exceed it is refused")
        ->check(memory_size());
    sub->add_flag("-q,--quiet", opt->quiet, "No progress reports");
    sub->callback(
        [opt] { lcts::with_threads(opt->params.threads, [&] { run_solve(*opt); }); });
}

}  // namespace radiosity::cmd
