#pragma once
// The solution and links files: VTK XML PolyData whose arrays are named in
// radiosity/file_schema.h.

#include <filesystem>
#include <optional>
#include <string>

#include "lcts/scene/scene.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/solver.h"

namespace radiosity {

/// The solution file: one polygon cell per leaf with cell data radiosity,
/// emission, reflectance, level, patch, primitive and element ids, point data
/// radiosity, and with `camera` the camera as field data (file_schema.h).
/// Nothing run-specific (method, time, date) is written.
std::string solution_vtp(const Solution& sol, const LeafMesh& mesh,
                         const std::optional<lcts::Camera>& camera = std::nullopt);

/// The links file: one line per link from the source element's centre to the
/// receiver's with the cell data and field data of file_schema.h (form factor,
/// visibility, the two elements and their corners, the method, the element
/// hierarchy). When links carry details (Link::detail) each link gets its
/// range `oracle_first`, `oracle_count` into the detail arrays: cell boxes,
/// nodes and kinds, or primitives and roles.
std::string links_vtp(const Solution& sol);

/// solution_vtp written to `path` (lcts::write_file_atomically).
void write_vtp(const std::filesystem::path& path, const Solution& sol,
               const LeafMesh& mesh,
               const std::optional<lcts::Camera>& camera = std::nullopt);

/// links_vtp written to `path` (lcts::write_file_atomically).
void write_links_vtp(const std::filesystem::path& path, const Solution& sol);

}  // namespace radiosity
