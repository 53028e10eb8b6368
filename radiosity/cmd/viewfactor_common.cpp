#include "radiosity/cmd/viewfactor_common.h"

#include <chrono>
#include <filesystem>
#include <optional>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/error.h"
#include "lcts/scene/load.h"
#include "lcts/scene/load_util.h"
#include "lcts/util/timer.h"
#include "lcts/viewfactor/vs3.h"
#include "radiosity/cmd/enum_option.h"
#include "radiosity/cmd/mpi_ranks.h"

namespace radiosity::cmd {

void add_view_factor_options(CLI::App* sub, ViewFactorInput& in) {
    sub->add_option("scene", in.scene, "Scene file (.obj, .nff, .ply, .vs3)")->required();
    add_enum_option(sub, "--surfaces", in.surfaces, lcts::kSurfaceGroupingNames,
                    "One surface per OBJ object, group, material or polygon");
    add_enum_option(sub, "--visibility", in.visibility, lcts::kVisibilityMethodNames,
                    "Visibility oracle");
    sub->add_option("--eps", in.eps,
                    "Target error of each F_ij from visibility (absolute; default 1e-4, "
                    "or the .vs3 file's eps)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--rays", in.rays,
                    "Visibility segments per oracle query (and points per pair with "
                    "exact shadows)")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    sub->add_option("--max-depth", in.max_depth,
                    "Binary subdivisions of one pair of input polygons")
        ->check(CLI::Range(0, 40))
        ->capture_default_str();
    add_enum_option(sub, "--enforce", in.enforce, lcts::kEnforcementNames,
                    "Adjustment of the matrix (default: closure for an enclosure, "
                    "else none)");
    sub->add_flag("--enclosure", in.enclosure,
                  "The surfaces form an enclosure (rows should sum to 1)");
    sub->add_option("--threads", in.threads, "Threads (0: all)")
        ->check(CLI::Range(0, 1024));
}

ComputedViewFactors compute_view_factors_for(const ViewFactorInput& in) {
    const lcts::Stopwatch clock;
    // Load the scene and its surfaces.
    lcts::Scene scene;
    lcts::SurfaceSet surfaces;
    bool enclosure = in.enclosure;
    double eps = lcts::ViewFactorParams{}.eps;
    const std::string ext =
        lcts::detail::to_lower(std::filesystem::path(in.scene).extension().string());
    if (ext == ".vs3") {
        if (in.surfaces != lcts::SurfaceGrouping::Object)
            throw CLI::ValidationError("--surfaces",
                                       "a .vs3 file names its own surfaces");
        lcts::Vs3File file = lcts::load_vs3_file(in.scene);
        scene = std::move(file.scene);
        surfaces = std::move(file.surfaces);
        enclosure = enclosure || file.control.enclosure;
        eps = file.control.eps;
    } else {
        scene = lcts::load_scene(in.scene);
        surfaces = lcts::make_surfaces(scene, in.surfaces);
    }
    if (in.eps > 0.0) eps = in.eps;
    if (surfaces.surfaces.empty())
        throw lcts::InputError(in.scene, 0, "no surfaces (only spheres and cones?)");

    lcts::ViewFactorParams params;
    params.visibility = in.visibility;
    params.eps = eps;
    params.rays = in.rays;
    params.max_depth = in.max_depth;
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    ComputedViewFactors out;
    out.matrix =
        lcts::compute_view_factors(surfaces, scene.geometry, &tree, params, mpi_ranks());
    const lcts::Enforcement e =
        in.enforce ? *in.enforce
                   : (enclosure ? lcts::Enforcement::Closure : lcts::Enforcement::None);
    out.report = lcts::enforce_view_factors(out.matrix, e);
    out.info.scene = in.scene;
    out.info.visibility = std::string(lcts::method_name(in.visibility));
    out.info.surfaces =
        ext == ".vs3" ? "vs3" : std::string(lcts::grouping_name(in.surfaces));
    out.info.eps = eps;
    out.info.enclosure = enclosure;
    out.info.seconds = clock.seconds();
    return out;
}

}  // namespace radiosity::cmd
