#pragma once
// A picture of a solution from the scene's camera, by ray casting.

#include <filesystem>
#include <string>

#include "lcts/kdtree/kdtree.h"
#include "lcts/render/image.h"
#include "lcts/scene/scene.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/solver.h"

namespace radiosity {

/// The solution's radiosity B seen from the scene's camera (or a default view
/// of the bounds) by ray casting with `tree` (over scene.geometry): per pixel
/// the leaf hit, its vertex radiosity interpolated (radiosity/leaf_mesh.h),
/// 2×2 supersampled; linear, in the unit of the emission (W/m²), the scene's
/// background where nothing is hit. `resolution` <= 0 uses the camera's.
lcts::Image render_radiosity(const lcts::Scene& scene, const Solution& sol,
                             const LeafMesh& mesh, const lcts::KdTree& tree,
                             int resolution = 0);

/// render_radiosity scaled by solution_exposure (the viewer's first frame uses
/// the same); lcts::encode_png then clamps and applies the sRGB curve.
lcts::Image render_solution(const lcts::Scene& scene, const Solution& sol,
                            const LeafMesh& mesh, const lcts::KdTree& tree,
                            int resolution = 0);

/// The picture file for `path`: when its extension is `.exr` (any case) an
/// OpenEXR file of the linear radiance L = B/π of a Lambertian surface
/// (W/(m²·sr), render_radiosity / π), else a PNG of render_solution.
std::string picture_file(const std::filesystem::path& path, const lcts::Scene& scene,
                         const Solution& sol, const LeafMesh& mesh,
                         const lcts::KdTree& tree, int resolution = 0);

/// The exposure of radiosity/exposure.h for the solution's leaves: their
/// luminance weighted by area, leaves that emit left out.
double solution_exposure(const Solution& sol, const LeafMesh& mesh);

}  // namespace radiosity
