#pragma once
// Exact occlusion seen from one point: the shadows that convex blockers cast
// from a point onto a convex polygon, and the form factor of their union; and
// its integral over the other polygon of a pair, a continuous integrand where
// sampled visibility is a step.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "lcts/geometry/vec.h"

namespace lcts {

/// The form factor from a differential area at `x` (unit normal `nx`) to the
/// convex polygon `poly`, which lies wholly in front of it: Lambert's
/// formula (1/2π) Σ_k γ_k nx · (R_k × R_k+1) / |R_k × R_k+1|, with R_k the
/// vertices less x and γ_k the angle between R_k and R_k+1; 0 for fewer than
/// three vertices.
double point_polygon_form_factor(const Vec3d& x, const Vec3d& nx,
                                 std::span<const Vec3d> poly);

/// The part of convex polygon `source` (unit normal `ns`, facing `x`) that
/// convex polygon `blocker` hides from `x`: the blocker clipped to the pyramid
/// with apex x and base `source`, projected from x onto the source's plane.
/// A convex polygon inside `source`, or empty when nothing is hidden.
std::vector<Vec3d> shadow_on(const Vec3d& x, std::span<const Vec3d> source,
                             const Vec3d& ns, std::span<const Vec3d> blocker);

/// The form factor from a differential area at `x` (unit normal `nx`) to the
/// part of `source` (unit normal `ns`, facing x and wholly in front of it)
/// hidden by any of `blockers` (convex polygons): the form factor of the union
/// of their shadows, cut into disjoint convex pieces (each shadow, largest
/// first, less the ones before it that it overlaps). nullopt when that takes
/// more than `max_terms` pieces.
std::optional<double> hidden_form_factor(const Vec3d& x, const Vec3d& nx,
                                         std::span<const Vec3d> source, const Vec3d& ns,
                                         std::span<const std::vector<Vec3d>> blockers,
                                         int max_terms);

/// The exchange area between convex polygons `a` and `b` that `blockers`
/// hide, and its standard error.
struct HiddenExchange {
    double hidden = 0.0;
    double error = 0.0;
};

/// The part of `unoccluded` (the exchange area between convex polygons `a`
/// and `b`, which face each other, each wholly in front of the other) that
/// `blockers` hide: unoccluded · Σ H(x_k) / Σ F(x_k) over the `n` stratified
/// points x_k that polygon_sample_points places on `a_samples` (a's vertices
/// in float, as the oracle samples them) with shifts drawn from `seed`, where
/// H is hidden_form_factor and F the point's form factor to b. So exactly 0
/// when no point sees a shadow and `unoccluded` when every point sees all of b
/// hidden. The error is the ratio's standard error with the points taken as
/// independent (stratification only makes it smaller); when no point sees a
/// shadow, that of the Laplace estimate 1/(n + 2) of the hidden share.
/// nullopt when some point's shadows need more than `max_terms` pieces.
std::optional<HiddenExchange> hidden_exchange(
    std::span<const Vec3d> a, std::span<const Vec3> a_samples, std::span<const Vec3d> b,
    double unoccluded, std::span<const std::vector<Vec3d>> blockers, int n,
    std::uint64_t seed, int max_terms);

}  // namespace lcts
