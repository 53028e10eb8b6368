#pragma once
// Writing a view-factor matrix and its report: dense CSV, MatrixMarket,
// JSON or View3D's text output, chosen by the file's extension.

#include <filesystem>
#include <optional>
#include <string>

#include "lcts/viewfactor/viewfactors.h"

namespace lcts {

enum class ViewFactorFormat : std::uint8_t {
    Csv,     ///< `.csv`: header "surface,<names...>", then one row per surface
    Mtx,     ///< `.mtx`: MatrixMarket coordinate real general, non-zeros only
    Json,    ///< `.json`: surfaces, F, report
    View3d,  ///< `.txt` or `.vf`: View3D's text output (areas, F rows, emittances)
};

/// The format for `path`'s extension (case-insensitive), or nullopt.
std::optional<ViewFactorFormat> format_for(const std::filesystem::path& path);

/// Run facts that go into the JSON report.
struct ViewFactorRunInfo {
    std::string scene;
    std::string visibility;
    std::string surfaces;  ///< grouping name
    double eps = 0.0;
    double seconds = 0.0;
    bool enclosure = false;
};

/// Writes `m` (after enforcement) and `report` to `path` in the format of its
/// extension, atomically (write_file_atomically: a failure leaves `path`
/// untouched). Values are printed with 17 significant digits (View3D: its own
/// fixed precision). Throws InputError(path, 0, ...) for an unknown extension
/// and std::runtime_error when writing fails.
void write_view_factors(const std::filesystem::path& path, const ViewFactorMatrix& m,
                        const ViewFactorReport& report, const ViewFactorRunInfo& info);

/// The JSON document write_view_factors writes for `.json`.
std::string view_factor_json(const ViewFactorMatrix& m, const ViewFactorReport& report,
                             const ViewFactorRunInfo& info);

}  // namespace lcts
