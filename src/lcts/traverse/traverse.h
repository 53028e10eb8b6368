#pragma once
// Reference ray queries over a kd-tree: Havran's recursive TA_B^rec, rope
// traversal and brute force. All return identical answers: the closest hit is
// the smallest t, ties broken by the smallest primitive id; every method calls
// Geometry::intersect on the whole segment [tmin, best t], so t is bit-equal.
//
// Exactness at cell boundaries. Let eps = 2^-18 · (largest absolute coordinate
// of the root box and the ray origin) and margin = 4·eps / max|dir_k|.
// - A point within eps of a split plane counts as on it; when the entry or exit
//   point of a cell is on the plane, TA_B^rec visits both children (Havran's
//   a[k] == s rule visits one): the builder stores a primitive touching a plane
//   on its own side only. A ray inside the plane gives both children its whole
//   interval.
// - The closest-hit search skips a pushed cell only when the best hit lies more
//   than `margin` before the cell's entry, so hits on or near a boundary are
//   compared with the primitives of the next cell too; the root box is grown by
//   eps before clipping.
// - Rope traversal uses the same rules; in a cell where the ray passes within
//   eps of an edge or corner, starts on a face or runs inside one (so it touches
//   more than the cells across its entry and exit faces), the ray's part in that
//   cell is traversed by TA_B^rec instead.
// What remains inexact: hits whose computed t is off by more than `margin` from
// the true crossing of a cell boundary (e.g. grazing polygons nearly parallel to
// the ray, in a cell other than the one holding them).

#include <algorithm>
#include <array>

#include "lcts/geometry/primitives.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/traverse/counters.h"

namespace lcts {

/// Primitives a query ignores (e.g. the two patches of a visibility link and
/// their back-to-back twins); kNoPrimitive entries ignore nothing.
class IgnorePrims {
  public:
    IgnorePrims() = default;
    IgnorePrims(std::uint32_t a, std::uint32_t b, std::uint32_t c = kNoPrimitive,
                std::uint32_t d = kNoPrimitive)
        : m_ids{a, b, c, d} {}
    bool contains(std::uint32_t p) const {
        return p == m_ids[0] || p == m_ids[1] || p == m_ids[2] || p == m_ids[3];
    }
    const std::array<std::uint32_t, 4>& ids() const { return m_ids; }
    /// True when it ignores no primitive.
    bool empty() const {
        return std::all_of(m_ids.begin(), m_ids.end(),
                           [](std::uint32_t id) { return id == kNoPrimitive; });
    }

  private:
    std::array<std::uint32_t, 4> m_ids{kNoPrimitive, kNoPrimitive, kNoPrimitive,
                                       kNoPrimitive};
};

/// Closest hit in [ray.tmin, ray.tmax] by TA_B^rec; an invalid Hit on a miss,
/// for an empty tree, a zero direction or tmin > tmax. `counters` accumulates
/// (one ray: steps = nodes visited, interior + leaf; intersection tests).
Hit closest_hit(const KdTree& tree, const Ray& ray, TraversalCounters& counters);
/// True when any primitive not in `ignore` meets the segment, by TA_B^rec
/// (stops at the first hit found, in any order; ignored ones are not tested).
bool any_hit(const KdTree& tree, const Ray& ray, TraversalCounters& counters,
             const IgnorePrims& ignore = {});

/// The same queries by rope traversal.
Hit closest_hit_rope(const KdTree& tree, const Ray& ray, TraversalCounters& counters);
bool any_hit_rope(const KdTree& tree, const Ray& ray, TraversalCounters& counters,
                  const IgnorePrims& ignore = {});

/// The same queries by testing every primitive.
Hit closest_hit_brute(const Geometry& geometry, const Ray& ray,
                      TraversalCounters& counters);
bool any_hit_brute(const Geometry& geometry, const Ray& ray, TraversalCounters& counters,
                   const IgnorePrims& ignore = {});

}  // namespace lcts
