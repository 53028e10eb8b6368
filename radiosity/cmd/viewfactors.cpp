// `radiosity viewfactors SCENE -o OUT.{csv,mtx,json,txt} [-o ...]
// [--surfaces object|group|material|polygon] [--visibility M] [--eps E]
// [--rays N] [--max-depth D] [--enforce none|reciprocity|closure]
// [--enclosure] [--threads N] [--quiet]`: the view-factor matrix between the
// named surfaces of a scene (.obj, .nff, .ply or View3D .vs3).
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/error.h"
#include "lcts/scene/load.h"
#include "lcts/scene/load_util.h"
#include "lcts/viewfactor/viewfactors.h"
#include "lcts/viewfactor/vs3.h"
#include "lcts/viewfactor/write.h"
#include "radiosity/cmd/commands.h"

namespace radiosity::cmd {
namespace {

struct ViewFactorOptions {
    std::string scene;
    std::vector<std::string> outputs;
    std::string surfaces = "object";
    std::string visibility = "shaft";
    std::string enforce;
    double eps = 0.0;  // 0: the file's (.vs3) or the default
    int rays = lcts::ViewFactorParams{}.rays;
    int max_depth = lcts::ViewFactorParams{}.max_depth;
    int threads = 0;
    bool enclosure = false;
    bool quiet = false;
};

void run_viewfactors(const ViewFactorOptions& opt) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<lcts::VisibilityMethod> method =
        lcts::parse_method(opt.visibility);
    if (!method)
        throw CLI::ValidationError(
            "--visibility",
            "unknown method '" + opt.visibility + "' (kd, embree, rope, shaft, hlcts)");
    const std::optional<lcts::SurfaceGrouping> grouping =
        lcts::parse_grouping(opt.surfaces);
    if (!grouping)
        throw CLI::ValidationError(
            "--surfaces",
            "unknown grouping '" + opt.surfaces + "' (object, group, material, polygon)");
    std::optional<lcts::Enforcement> enforce;
    if (!opt.enforce.empty()) {
        enforce = lcts::parse_enforcement(opt.enforce);
        if (!enforce)
            throw CLI::ValidationError(
                "--enforce",
                "unknown enforcement '" + opt.enforce + "' (none, reciprocity, closure)");
    }
    for (const std::string& out : opt.outputs)
        if (!lcts::format_for(out))
            throw CLI::ValidationError(
                "--output",
                "unknown format of '" + out + "' (.csv, .mtx, .json, .txt, .vf)");
    std::optional<tbb::global_control> limit;
    if (opt.threads > 0)
        limit.emplace(tbb::global_control::max_allowed_parallelism, opt.threads);

    // Load the scene and its surfaces.
    lcts::Scene scene;
    lcts::SurfaceSet surfaces;
    bool enclosure = opt.enclosure;
    double eps = lcts::ViewFactorParams{}.eps;
    const std::string ext =
        lcts::detail::to_lower(std::filesystem::path(opt.scene).extension().string());
    if (ext == ".vs3") {
        lcts::Vs3File file = lcts::load_vs3_file(opt.scene);
        if (opt.surfaces != "object")
            throw CLI::ValidationError("--surfaces",
                                       "a .vs3 file names its own surfaces");
        scene = std::move(file.scene);
        surfaces = std::move(file.surfaces);
        enclosure = enclosure || file.control.enclosure;
        eps = file.control.eps;
    } else {
        scene = lcts::load_scene(opt.scene);
        surfaces = lcts::make_surfaces(scene, *grouping);
    }
    if (opt.eps > 0.0) eps = opt.eps;
    if (surfaces.surfaces.empty())
        throw lcts::InputError(opt.scene, 0, "no surfaces (only spheres and cones?)");

    lcts::ViewFactorParams params;
    params.visibility = *method;
    params.eps = eps;
    params.rays = opt.rays;
    params.max_depth = opt.max_depth;
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    lcts::ViewFactorMatrix m =
        lcts::compute_view_factors(surfaces, scene.geometry, &tree, params);
    const lcts::Enforcement e =
        enforce ? *enforce
                : (enclosure ? lcts::Enforcement::Closure : lcts::Enforcement::None);
    const lcts::ViewFactorReport report = lcts::enforce_view_factors(m, e);

    lcts::ViewFactorRunInfo info;
    info.scene = opt.scene;
    info.visibility = std::string(lcts::method_name(*method));
    info.surfaces = ext == ".vs3" ? "vs3" : opt.surfaces;
    info.eps = eps;
    info.enclosure = enclosure;
    info.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const std::string& out : opt.outputs)
        lcts::write_view_factors(out, m, report, info);

    if (!opt.quiet) {
        std::printf(
            "%s: %zu surfaces, %llu piece pairs, %llu rays (%s), %.2f s\n"
            "row sums: max |sum - 1| %.3g before (bound %.3g), %.3g after (enforce %s)\n"
            "reciprocity: max error %.3g before, %.3g after\n",
            opt.scene.c_str(), m.size(),
            static_cast<unsigned long long>(m.stats.piece_pairs),
            static_cast<unsigned long long>(m.stats.rays), info.visibility.c_str(),
            info.seconds, report.max_row_sum_error_before, report.max_row_sum_bound,
            report.max_row_sum_error_after,
            std::string(lcts::enforcement_name(e)).c_str(),
            report.max_reciprocity_error_before, report.max_reciprocity_error_after);
        if (m.stats.pairs_above_eps > 0)
            std::printf(
                "warning: %llu surface pairs kept an error bound above eps %.3g "
                "(raise --max-depth or --rays)\n",
                static_cast<unsigned long long>(m.stats.pairs_above_eps), eps);
        for (const std::string& out : opt.outputs) std::printf("wrote %s\n", out.c_str());
    }
}

}  // namespace

void add_viewfactors_command(CLI::App& app) {
    auto opt = std::make_shared<ViewFactorOptions>();
    CLI::App* sub = app.add_subcommand(
        "viewfactors", "View factors between the named surfaces of a scene");
    sub->add_option("scene", opt->scene, "Scene file (.obj, .nff, .ply, .vs3)")
        ->required();
    sub->add_option("-o,--output", opt->outputs,
                    "Output file(s): .csv (dense), .mtx (MatrixMarket), .json (with the "
                    "report), .txt or .vf (View3D text)")
        ->required();
    sub->add_option("--surfaces", opt->surfaces,
                    "One surface per OBJ object, group, material or polygon")
        ->capture_default_str();
    sub->add_option("--visibility", opt->visibility,
                    "Visibility oracle: kd, embree, rope, shaft or hlcts")
        ->capture_default_str();
    sub->add_option(
           "--eps", opt->eps,
           "Error bound on each F_ij from visibility (absolute; default 1e-4, or "
           "the .vs3 file's eps)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--rays", opt->rays, "Visibility segments per oracle query")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    sub->add_option("--max-depth", opt->max_depth,
                    "Binary subdivisions of one pair of input polygons")
        ->check(CLI::Range(0, 40))
        ->capture_default_str();
    sub->add_option("--enforce", opt->enforce,
                    "none, reciprocity or closure (default: closure for an enclosure, "
                    "else none)");
    sub->add_flag("--enclosure", opt->enclosure,
                  "The surfaces form an enclosure (rows should sum to 1)");
    sub->add_option("--threads", opt->threads, "Threads (0: all)")
        ->check(CLI::Range(0, 1024));
    sub->add_flag("-q,--quiet", opt->quiet, "No summary on stdout");
    sub->callback([opt] { run_viewfactors(*opt); });
}

}  // namespace radiosity::cmd
