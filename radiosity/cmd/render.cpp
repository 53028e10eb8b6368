// `radiosity render SCENE [--method M] [--resolution N] [-o OUT.png]
// [--stats OUT.json] [--threads N] [--camera from,at,up,fov]
// [--kd-preset paper|default] [--quiet] [--window N] [--coherence OUT.png]
// [--compare] [--verify]`: ray casting (hidden-surface removal); the LCTS methods
// slcts-1d, slcts-2d, hlcts-1d and hlcts-2d add alpha, gamma, lcts_built,
// lcts_seconds and mismatches to the stats.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/render/image.h"
#include "lcts/render/lcts_render.h"
#include "lcts/render/render.h"
#include "lcts/render/stats.h"
#include "lcts/scene/error.h"
#include "lcts/scene/load.h"
#include "lcts/util/memory.h"
#include "lcts/util/output_files.h"
#include "lcts/util/progress.h"
#include "lcts/util/threads.h"
#include "lcts/visibility/embree_scene.h"
#include "radiosity/camera_text.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/enum_option.h"
#include "radiosity/cmd/validators.h"

namespace radiosity::cmd {
namespace {

struct RenderOptions {
    std::string scene;
    lcts::RenderMethod method = lcts::RenderMethod::Hierarchical;
    int resolution = 0;                 // 0: the scene camera's resolution
    std::optional<std::string> output;  // none: out/<scene stem>.png
    std::optional<std::string> stats;   // none: no stats file
    int threads = 0;                    // 0: all hardware threads
    std::string camera;                 // empty: the scene's camera
    lcts::KdPreset preset = lcts::KdPreset::Default;
    bool quiet = false;
    int window = 5;  // LCTS methods: undersampling window / bisection stop
    std::optional<std::string> coherence;  // LCTS methods: Figure 8 picture
    bool compare = false;                  // also trace hierarchically for alpha
    bool verify = false;  // LCTS methods: count pixels differing from hierarchical
    std::optional<std::string> max_memory;  // none: lcts::default_memory_budget()
};

bool is_lcts(lcts::RenderMethod m) {
    return m == lcts::RenderMethod::Slcts1D || m == lcts::RenderMethod::Slcts2D ||
           m == lcts::RenderMethod::Hlcts1D || m == lcts::RenderMethod::Hlcts2D;
}

lcts::LctsScheme scheme_of(lcts::RenderMethod m) {
    switch (m) {
        case lcts::RenderMethod::Slcts1D:
            return lcts::LctsScheme::Slcts1D;
        case lcts::RenderMethod::Slcts2D:
            return lcts::LctsScheme::Slcts2D;
        case lcts::RenderMethod::Hlcts1D:
            return lcts::LctsScheme::Hlcts1D;
        default:
            return lcts::LctsScheme::Hlcts2D;
    }
}

// The camera of --camera (radiosity/camera_text.h), or nullopt with `error`.
std::optional<lcts::Camera> parse_camera(const std::string& text, std::string& error) {
    CameraValues v;
    error = parse_camera_text(text, v);
    if (!error.empty()) return std::nullopt;
    auto vec = [](const std::array<double, 3>& a) {
        return lcts::Vec3(static_cast<float>(a[0]), static_cast<float>(a[1]),
                          static_cast<float>(a[2]));
    };
    lcts::Camera cam;
    cam.from = vec(v.from);
    cam.at = vec(v.at);
    cam.up = vec(v.up);
    cam.angle = static_cast<float>(v.angle);
    return cam;
}

// The picture's path: -o, or out/<scene stem>.png.
std::filesystem::path output_of(const RenderOptions& opt) {
    if (opt.output) return *opt.output;
    std::string stem = std::filesystem::path(opt.scene).stem().string();
    if (stem.empty()) stem = "render";
    return std::filesystem::path("out") / (stem + ".png");
}

void run_render(const RenderOptions& opt) {
    // Parse everything that can fail before doing any work.
    std::optional<lcts::Camera> camera;
    if (!opt.camera.empty()) {
        std::string error;
        camera = parse_camera(opt.camera, error);
        if (!camera) throw CLI::ValidationError("--camera", error);
    }
    const int threads = lcts::current_threads();
    std::vector<lcts::OutputPath> outputs{{"-o", output_of(opt)}};
    if (opt.stats) outputs.push_back({"--stats", *opt.stats});
    if (opt.coherence) outputs.push_back({"--coherence", *opt.coherence});
    lcts::check_output_paths(outputs, {opt.scene});

    const lcts::Scene scene = lcts::load_scene(opt.scene);
    if (!camera) camera = scene.camera;
    if (!camera)
        throw lcts::InputError(
            opt.scene, 0,
            "the scene has no camera (NFF 'v' block, or OBJ '# camera' "
            "comment); give one with --camera from,at,up,fov");
    const int resolution = opt.resolution > 0 ? opt.resolution : camera->resolution;
    if (resolution < 1)
        throw lcts::InputError(opt.scene, 0, "camera resolution must be positive");
    // The image, its 8-bit copy and its PNG, and for the LCTS methods their
    // per-pixel bookkeeping: refuse before rendering what cannot fit.
    const double pixels = static_cast<double>(resolution) * resolution;
    const double need = pixels * (is_lcts(opt.method) ? 48.0 : 24.0);
    const double budget =
        static_cast<double>(opt.max_memory ? lcts::parse_memory_size(*opt.max_memory)
                                           : lcts::default_memory_budget());
    if (need > budget)
        throw lcts::InputError(opt.scene, 0,
                               "a " + std::to_string(resolution) +
                                   "² image needs about " + lcts::readable_bytes(need) +
                                   ", more than the " + lcts::readable_bytes(budget) +
                                   " budget (--max-memory MB, default 3/4 of the "
                                   "available memory)");

    // Acceleration structure for the method.
    std::unique_ptr<lcts::KdTree> tree;
    std::unique_ptr<lcts::EmbreeScene> embree;
    if (lcts::uses_kdtree(opt.method))
        tree =
            std::make_unique<lcts::KdTree>(scene.geometry, lcts::params_for(opt.preset));
    if (opt.method == lcts::RenderMethod::Embree)
        embree = std::make_unique<lcts::EmbreeScene>(scene.geometry);
    lcts::RenderSettings settings;
    settings.resolution = resolution;
    std::unique_ptr<lcts::BlockTracer> tracer;
    const lcts::LctsTracer* lcts_tracer = nullptr;
    if (is_lcts(opt.method)) {
        lcts::LctsRenderOptions lo;
        lo.scheme = scheme_of(opt.method);
        lo.window = opt.window;
        lo.verify = opt.verify;
        auto t = std::make_unique<lcts::LctsTracer>(*tree, lo, resolution);
        lcts_tracer = t.get();
        tracer = std::move(t);
        settings.block_size =
            lcts::LctsTracer::preferred_block_size(lo.scheme, lo.window);
    } else {
        tracer =
            lcts::make_tracer(opt.method, scene.geometry, {tree.get(), embree.get()});
    }
    lcts::RenderResult result;
    {
        lcts::Progress progress(
            "render", static_cast<std::uint64_t>(resolution) * resolution, !opt.quiet);
        result = lcts::render(scene, *camera, settings, *tracer, &progress);
    }

    // α: the same rays by hierarchical traversal
    std::optional<double> alpha;
    if (opt.compare && tree && result.stats.has_counters) {
        const auto hier = lcts::make_tracer(lcts::RenderMethod::Hierarchical,
                                            scene.geometry, {tree.get(), nullptr});
        const lcts::RenderResult h = lcts::render(scene, *camera, settings, *hier);
        if (h.stats.counters.steps > 0)
            alpha = double(result.stats.counters.steps) / double(h.stats.counters.steps);
    }
    // Outputs, staged and committed together.
    lcts::OutputFiles files;
    if (opt.coherence && lcts_tracer)
        files.stage(*opt.coherence,
                    lcts::encode_png(lcts_tracer->coherence_image(result.image)));
    if (lcts_tracer && opt.verify)
        std::printf("verify: %llu of %llu pixels differ from hierarchical traversal\n",
                    static_cast<unsigned long long>(lcts_tracer->stats().mismatches),
                    static_cast<unsigned long long>(lcts_tracer->stats().verified));

    const std::filesystem::path out = output_of(opt);
    files.stage(out, lcts::encode_png(result.image));
    if (opt.stats) {
        lcts::RenderRunInfo info;
        info.scene = opt.scene;
        info.method = opt.method;
        info.resolution = resolution;
        info.threads = threads;
        if (tree) {
            info.kd_preset = opt.preset;
            info.kd = tree->stats();
        }
        if (embree) info.embree_commit_seconds = embree->commit_seconds();
        nlohmann::json j = lcts::render_stats_json(result.stats, info);
        j["alpha"] = alpha ? nlohmann::json(*alpha) : nlohmann::json(nullptr);
        if (lcts_tracer) {
            const lcts::LctsRenderStats ls = lcts_tracer->stats();
            j["gamma"] = ls.gamma();
            j["lcts_built"] = ls.built;
            j["lcts_seconds"] = ls.seconds;
            j["window"] = opt.window;
            j["mismatches"] =
                opt.verify ? nlohmann::json(ls.mismatches) : nlohmann::json(nullptr);
        } else {
            j["gamma"] = j["lcts_built"] = j["lcts_seconds"] = j["mismatches"] = nullptr;
        }
        files.stage(*opt.stats, j.dump(2) + "\n");
    }
    files.commit();
    if (opt.coherence && lcts_tracer) std::printf("wrote %s\n", opt.coherence->c_str());
    std::printf("wrote %s (%dx%d, %s, %.3f s ray shooting, %.2f Mrays/s)\n",
                out.string().c_str(), resolution, resolution,
                std::string(lcts::method_name(opt.method)).c_str(),
                result.stats.seconds_ray_shooting,
                result.stats.seconds_ray_shooting > 0
                    ? result.stats.rays / result.stats.seconds_ray_shooting * 1e-6
                    : 0.0);
    if (opt.stats) std::printf("wrote %s\n", opt.stats->c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto opt = std::make_shared<RenderOptions>();
    CLI::App* sub = app.add_subcommand(
        "render", "Ray-cast a scene (hidden-surface removal) to a PNG image");
    sub->add_option("scene", opt->scene, "Scene file (.nff, .obj, .ply)")->required();
    add_enum_option(sub, "--method", opt->method, lcts::kRenderMethodNames,
                    "Closest-hit method");
    sub->add_option("--resolution", opt->resolution,
                    "Image edge in pixels (default: the scene camera's)")
        ->check(CLI::Range(1, 16384));
    sub->add_option("-o,--output", opt->output, "Output PNG (default: out/<scene>.png)");
    sub->add_option("--stats", opt->stats, "Write statistics as JSON to this file");
    sub->add_option("--threads", opt->threads, "Worker threads (default: all)")
        ->check(CLI::Range(1, 1024));
    sub->add_option("--camera", opt->camera,
                    "Camera fx,fy,fz,ax,ay,az,ux,uy,uz,angle (NFF convention: angle in "
                    "degrees between the first and last pixel centres)")
        ->check(CLI::Validator(
            [](const std::string& text) {
                std::string error;
                return parse_camera(text, error) ? std::string() : error;
            },
            "CAMERA", "camera"));
    add_enum_option(sub, "--kd-preset", opt->preset, lcts::kKdPresetNames,
                    "kd-tree builder preset");
    sub->add_flag("-q,--quiet", opt->quiet, "No progress bar");
    sub->add_option("--max-memory", opt->max_memory,
                    "Memory budget, e.g. 512M or 4G (default: half the available "
                    "memory); a larger image is refused before rendering")
        ->check(memory_size());
    sub->add_option("--window", opt->window,
                    "LCTS methods: SLCTS window edge N (N×1 / N×N pixels), HLCTS "
                    "bisection stop (default 5)")
        ->check(CLI::Range(2, 1024));
    sub->add_option("--coherence", opt->coherence,
                    "LCTS methods: write the traversal-coherence picture (Figure 8)");
    sub->add_flag("--compare", opt->compare,
                  "Also trace hierarchically and report alpha (steps ratio)");
    sub->add_flag(
        "--verify", opt->verify,
        "LCTS methods: trace every pixel hierarchically too, report mismatches");
    sub->callback([opt] { lcts::with_threads(opt->threads, [&] { run_render(*opt); }); });
}

}  // namespace radiosity::cmd
