#pragma once
// Reading radiosity solutions and link files for the viewer, with VTK's own
// messages captured so that bad input becomes one line, not a stack trace.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

namespace lcts::view {

/// Bad input file: what() is one line, "FILE: problem".
class ViewerInputError : public std::runtime_error {
  public:
    ViewerInputError(const std::filesystem::path& file, const std::string& problem)
        : std::runtime_error(file.string() + ": " + problem) {}
};

/// Routes every VTK error and warning into an in-memory list instead of the
/// terminal (idempotent; call once before touching VTK).
void capture_vtk_messages();

/// Returns the VTK error messages collected since the last call, one line
/// each with the "ERROR: In file, line" header stripped, and forgets them.
/// Warnings are dropped.
std::vector<std::string> take_vtk_errors();

/// Reads a radiosity solution: `.vtp` (VTK XML PolyData), `.vtu` (XML
/// UnstructuredGrid) or `.vtk` (legacy), converted to polygons in the file's
/// cell order. Requires at least one polygon, only surface cells, point ids
/// that name points of the file, and a cell-data array `radiosity` with 3
/// components; point-data `radiosity`, if present, must have 3 components
/// too, and the other cell arrays of radiosity/file_schema.h, if present,
/// their components (surface and material ids indices into their name tables,
/// or −1). Reads schema versions 1 (no `schema_version`) to
/// radiosity::schema::kVersion. Throws ViewerInputError otherwise (missing,
/// empty, corrupt file, unknown extension, newer schema version).
vtkSmartPointer<vtkPolyData> read_solution(const std::filesystem::path& file);

/// Reads a links file (same formats): line cells (point ids checked as for
/// solutions) with cell data
/// `form_factor`, `source_element`, `receiver_element` (1 component each) and
/// optionally `visibility`, and optionally the oracle's per-link details:
/// cell data `oracle_first`, `oracle_count` giving ranges inside field data
/// `hlcts_cells` (6 components) or `shaft_candidates` (1 component), with
/// optional `hlcts_kind` / `shaft_boundary` alongside. Throws
/// ViewerInputError when that is not what the file holds.
/// Optional field data `element_parent` (1 component, the parent element
/// id of every element id, −1 for a root) must be a forest of integer ids
/// (hierarchy_problem()) that every link's two elements lie in.
vtkSmartPointer<vtkPolyData> read_links(const std::filesystem::path& file);

/// The hierarchy of a links file that passed read_links(): `element_parent`
/// as ids, or empty when the file has none.
std::vector<long long> element_parents(vtkPolyData* links);

/// Throws ViewerInputError (naming `links_file`) when the links file has a
/// hierarchy that does not hold every element of `solution`.
void check_links_match(const std::filesystem::path& links_file, vtkPolyData* links,
                       vtkPolyData* solution);

}  // namespace lcts::view
