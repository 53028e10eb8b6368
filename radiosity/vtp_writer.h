#pragma once
// The solution and links files: VTK XML PolyData whose arrays are named in
// radiosity/file_schema.h.

#include <filesystem>
#include <string>

#include "lcts/scene/scene.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/solver.h"

namespace radiosity {

/// The solution file (schema version 2 of file_schema.h): one polygon cell per
/// leaf of `mesh` with cell data radiosity, emission, reflectance, irradiance,
/// luminance, display_luminance (the active scalars), area, level, patch,
/// primitive, element, surface and material ids; point data radiosity,
/// luminance and display_luminance (active); field data schema_version,
/// surface_names and material_names (from `scene`'s OBJ names and materials),
/// units, exposure, and the scene's camera when it has one. Nothing
/// run-specific (method, time, date) is written.
std::string solution_vtp(const lcts::Scene& scene, const Solution& sol,
                         const LeafMesh& mesh);

/// The links file: one line per link from the source element's centre to the
/// receiver's with the cell data and field data of file_schema.h (form factor,
/// visibility, the two elements and their corners, the method, the element
/// hierarchy). When links carry details (Link::detail) each link gets its
/// range `oracle_first`, `oracle_count` into the detail arrays: cell boxes,
/// nodes and kinds, or primitives and roles.
std::string links_vtp(const Solution& sol);

/// solution_vtp written to `path` (lcts::write_file_atomically).
void write_vtp(const std::filesystem::path& path, const lcts::Scene& scene,
               const Solution& sol, const LeafMesh& mesh);

/// links_vtp written to `path` (lcts::write_file_atomically).
void write_links_vtp(const std::filesystem::path& path, const Solution& sol);

}  // namespace radiosity
