#pragma once
// The solution and links files: VTK XML PolyData whose arrays are named in
// radiosity/file_schema.h.

#include <filesystem>
#include <optional>

#include "lcts/scene/scene.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/solver.h"

namespace radiosity {

/// Writes the leaf mesh: one polygon cell per leaf with cell data radiosity,
/// emission, reflectance, level, patch, primitive and element ids, point data
/// radiosity, and with `camera` the camera as field data (file_schema.h).
/// Nothing run-specific (method, time, date) is written. Atomic (temp + rename).
void write_vtp(const std::filesystem::path& path, const Solution& sol,
               const LeafMesh& mesh,
               const std::optional<lcts::Camera>& camera = std::nullopt);

/// Writes the links: one line per link from the source element's centre to
/// the receiver's with the cell data and field data of file_schema.h (form
/// factor, visibility, the two elements and their corners, the method, the
/// element hierarchy). When links carry details (Link::detail) each link gets
/// its range `oracle_first`, `oracle_count` into the detail arrays: cell boxes,
/// nodes and kinds, or primitives and roles. Atomic.
void write_links_vtp(const std::filesystem::path& path, const Solution& sol);

}  // namespace radiosity
