#pragma once
// Outputs of a solve: the leaf mesh (.vtp) with cell and crack-free vertex
// radiosity, the links (.vtp), the statistics (JSON) and a picture (PNG) of
// the solution from the scene's camera.

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lcts/kdtree/kdtree.h"
#include "lcts/render/image.h"
#include "lcts/scene/scene.h"
#include "radiosity/solver.h"

namespace radiosity {

/// The leaf elements as a mesh with one shared vertex pool per patch.
/// Vertex radiosity is the area-weighted mean of the incident leaves; T-vertices
/// (a vertex inside a neighbouring leaf's edge) take the linear interpolation of
/// that edge's end values, coarsest edges first, so Gouraud shading has no
/// cracks.
struct LeafMesh {
    std::vector<lcts::Vec3> points;
    std::vector<lcts::Vec3> point_radiosity;
    std::vector<std::uint32_t> leaves;                ///< element id per cell
    std::vector<std::array<std::uint32_t, 4>> cells;  ///< point ids (count of the leaf)
    /// Cell index per element id (−1 for interior elements).
    std::vector<std::int32_t> cell_of_element;
};

LeafMesh build_leaf_mesh(const Solution& sol);

/// Writes the leaf mesh as VTK XML PolyData: one polygon cell per leaf with cell
/// data `radiosity`, `emission`, `reflectance` (3 × float32), `level`,
/// `patch_id`, `primitive_id` (the scene primitive of the patch), `element_id`
/// (int32) and point data `radiosity` (3 × float32). With `camera`, field data
/// `camera` (10 × float32: from, at, up, full angle in degrees) for viewers.
/// Nothing run-specific (method, time, date) is written. Atomic (temp + rename).
void write_vtp(const std::filesystem::path& path, const Solution& sol,
               const LeafMesh& mesh,
               const std::optional<lcts::Camera>& camera = std::nullopt);

/// Writes the links as VTK XML PolyData: one line per link from the source
/// element's centre to the receiver's, cell data `form_factor` (unoccluded),
/// `visibility` (float32), `source_element`, `receiver_element` (int32) and the
/// two elements' corners `source_polygon`, `receiver_polygon` (12 × float32;
/// NaN fourth corner for triangles); field data `visibility_method` (one
/// string, lcts::method_name) and `element_parent` (int32 per element id: the
/// parent element, −1 for a patch's root). Links carrying details (Link::detail) add cell
/// data `oracle_first` (int64), `oracle_count` (int32): each link's range in
/// the field-data arrays of its oracle —
/// hlcts: `hlcts_cells` (6 × float32: xmin, ymin, zmin, xmax, ymax, zmax of a
/// cut entry's kd cell; a unified run of empty leaves spans its first and last
/// leaf), `hlcts_node` (2 × int32: kd node, last leaf of the run), `hlcts_kind`
/// (uint8: 0 interior node, 1 leaf with primitives, 2 empty leaf or run);
/// shaft: `shaft_candidates` (int32 primitive ids), `shaft_boundary` (uint8: 1
/// for a boundary primitive, 0 for a blocker).
/// `tree` is the kd-tree the oracle used; it is needed (std::invalid_argument
/// otherwise) when links carry hlcts details. Atomic.
void write_links_vtp(const std::filesystem::path& path, const Solution& sol,
                     const lcts::KdTree* tree = nullptr);

/// Renders the solution from the scene's camera (or a default view of the
/// bounds) by ray casting with `tree` (over scene.geometry): per pixel the leaf
/// hit, its vertex radiosity interpolated, 2×2 supersampled. Tone map: an
/// exposure that puts the 99th percentile of non-emitter luminance at 0.9;
/// lcts::write_png then clamps and applies the sRGB curve (≈ gamma 2.2).
/// `resolution` <= 0 uses the camera's.
lcts::Image render_solution(const lcts::Scene& scene, const Solution& sol,
                            const LeafMesh& mesh, const lcts::KdTree& tree,
                            int resolution = 0);

/// Writes the image as PNG via a temporary file and rename.
void write_png_atomically(const std::filesystem::path& path, const lcts::Image& image);

/// The statistics JSON of a solve (keys as documented in the README).
/// `seconds_output` and `seconds_total` are measured by the caller.
nlohmann::json stats_json(const lcts::Scene& scene, const Solution& sol,
                          const SolverParams& params, double seconds_output,
                          double seconds_total);

/// Peak resident memory of this process in MB (VmHWM), 0 when unknown.
double peak_memory_mb();

}  // namespace radiosity
