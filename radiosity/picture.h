#pragma once
// A picture of a solution from the scene's camera, by ray casting.

#include "lcts/kdtree/kdtree.h"
#include "lcts/render/image.h"
#include "lcts/scene/scene.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity/solver.h"

namespace radiosity {

/// Renders the solution from the scene's camera (or a default view of the
/// bounds) by ray casting with `tree` (over scene.geometry): per pixel the leaf
/// hit, its vertex radiosity interpolated, 2×2 supersampled, scaled by the
/// exposure of radiosity/exposure.h over the leaves (the viewer's first
/// frame uses the same); lcts::write_png then clamps and applies the sRGB
/// curve (≈ gamma 2.2). `resolution` <= 0 uses the camera's.
lcts::Image render_solution(const lcts::Scene& scene, const Solution& sol,
                            const LeafMesh& mesh, const lcts::KdTree& tree,
                            int resolution = 0);

/// The exposure of radiosity/exposure.h for the solution's leaves: their
/// luminance weighted by area, leaves that emit left out.
double solution_exposure(const Solution& sol, const LeafMesh& mesh);

}  // namespace radiosity
