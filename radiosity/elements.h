#pragma once
// The element quadtree of the solver: one root element per input patch, split
// into four children (quad → 4 quads, triangle → 4 triangles) on demand.
// Corners are exact patch parameters, so neighbours share bit-identical
// corner positions.

#include <cstdint>

#include "radiosity/solver.h"

namespace radiosity {

/// A well-mixed 64-bit hash of two keys (element keys, link seeds).
std::uint64_t mix_keys(std::uint64_t a, std::uint64_t b);

/// Appends one root element per patch of `sol` (element i is the root of patch
/// i), each with the patch's area and its emission as radiosity, and sets
/// `sol.samples_per_element` to `samples` (>= 0): every element made from here
/// on gets that many visibility sample points.
void make_root_elements(Solution& sol, int samples);

/// Splits leaf element `id` into four children appended to `sol.elements`;
/// they inherit the parent's radiosity and irradiance. Invalidates references
/// into `sol.elements`.
void subdivide_element(Solution& sol, std::uint32_t id);

/// Element `id` as one end of a link: its corners, its patch's primitive, its
/// sample points and normal (valid until elements are added).
lcts::LinkPolygon link_polygon(const Solution& sol, std::uint32_t id);

/// Bytes an element takes with its sample points.
std::size_t element_bytes(const Solution& sol);

}  // namespace radiosity
