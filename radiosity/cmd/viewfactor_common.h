#pragma once
// What `viewfactors` and `exchange` share: the scene and surface options, and
// computing the enforced matrix from them.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

#include "lcts/viewfactor/surfaces.h"
#include "lcts/viewfactor/viewfactors.h"
#include "lcts/viewfactor/write.h"

namespace radiosity::cmd {

struct ViewFactorInput {
    std::string scene;
    lcts::SurfaceGrouping surfaces = lcts::SurfaceGrouping::Object;
    lcts::VisibilityMethod visibility = lcts::VisibilityMethod::Shaft;
    std::optional<lcts::Enforcement> enforce;  // none given: closure for an enclosure, else none
    double eps = 0.0;     // 0: the .vs3 file's, else the library default
    int rays = lcts::ViewFactorParams{}.rays;
    int max_depth = lcts::ViewFactorParams{}.max_depth;
    int threads = 0;
    bool enclosure = false;
};

/// Adds the scene argument and the view-factor options to `sub`.
void add_view_factor_options(CLI::App* sub, ViewFactorInput& in);

struct ComputedViewFactors {
    lcts::ViewFactorMatrix matrix;  ///< after enforcement
    lcts::ViewFactorReport report;
    lcts::ViewFactorRunInfo info;
};

/// Validates the options (CLI::ValidationError), loads the scene (InputError
/// for bad input), computes and enforces the matrix.
ComputedViewFactors compute_view_factors_for(const ViewFactorInput& in);

}  // namespace radiosity::cmd
