#pragma once
// Traversal trees (Havran & Bittner 2000, §4.2.1) and traversal that starts
// from a cut of the kd-tree (the HLCTS, §4.2.2) or from a leaf (SLCTS, §4.1).
//
// A traversal tree records one ray's run of TA_B^rec: one record per visited
// kd node with its traversal decision and its exit plane; the first child is
// the kd child visited first, the second child (if any) the one pushed on the
// stack (visited later, or never when the ray terminated: TERMINATION).

#include <cstdint>
#include <span>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/traverse/counters.h"
#include "lcts/traverse/traverse.h"

namespace lcts {

/// Traversal decision at a visited kd node (§4.2.1). For a leaf, or for a node
/// that was pushed but never visited because the ray terminated: Termination.
/// LeftRight/RightLeft: both children, in that order (the first one is the
/// record's `first` child). Note: when the entry or exit point lies on the
/// split plane (within the traversal tolerance) both children are visited, one
/// of them over a degenerate interval; see traverse.h.
enum class TraversalDecision : std::uint8_t {
    Left,
    Right,
    LeftRight,
    RightLeft,
    Termination
};

/// Exit plane codes. An interior kd node id (< kExitRootFace) names that node's
/// split plane; kExitRootFace + f (f = 2·axis + (0 low, 1 high)) a face of the
/// tree's root box; kExitSegmentEnd means the segment ends inside the cell.
inline constexpr std::uint32_t kExitRootFace = 0xfffffff0u;
/// True when exit plane code `p` names a kd node's split plane.
inline constexpr bool is_kd_plane(std::uint32_t p) {
    return p < kExitRootFace;
}
inline constexpr std::uint32_t kExitSegmentEnd = 0xffffffffu;
inline constexpr std::uint32_t kNoRecord = 0xffffffffu;

/// One record of a traversal tree.
struct TraversalTreeNode {
    std::uint32_t kd_node = 0;                   ///< stable kd node id
    std::uint32_t exit_plane = kExitSegmentEnd;  ///< where the ray leaves the cell
    std::uint32_t first = kNoRecord;             ///< record of the child visited first
    std::uint32_t second = kNoRecord;  ///< record of the child pushed on the stack
    TraversalDecision decision = TraversalDecision::Termination;
};

/// A recorded traversal: records (indices are stable within one recording),
/// the roots (one per started entry: a single root, kd node 0, for a traversal
/// from the root; one per cut entry, in order, for a traversal from a cut), and
/// the leaves visited in order. `hit` is the closest hit for
/// RecordMode::ClosestHit and invalid for FullSegment.
struct TraversalTree {
    std::vector<TraversalTreeNode> nodes;
    std::vector<std::uint32_t> roots;
    std::vector<std::uint32_t> leaves;
    Hit hit;
    void clear() {
        nodes.clear();
        roots.clear();
        leaves.clear();
        hit = Hit{};
    }
};

/// FullSegment: visit every leaf along the segment, test no primitive (the
/// boundary rays of patch-to-patch shafts). ClosestHit: the normal closest-hit
/// query with early termination; pushed nodes left unvisited stay Termination.
enum class RecordMode : std::uint8_t { FullSegment, ClosestHit };

/// Runs TA_B^rec from the root over `ray` and records its traversal tree into
/// `out` (cleared first). A ray missing the root box gives no records and no
/// roots. `counters` accumulates (one ray).
void record_traversal(const KdTree& tree, const Ray& ray, RecordMode mode,
                      TraversalTree& out, TraversalCounters& counters);

/// One entry of a cut: a kd node and the parametric interval [t_entry, t_exit]
/// of the ray inside that node's cell (t in units of |ray.dir|). Entries must
/// be given in the order the ray meets them (increasing t_entry); together
/// their cells must contain every point of the segment inside the root box,
/// otherwise primitives may be missed. The entry and exit points are computed
/// from the t values as ray.org + t·ray.dir; when `entry_plane`/`exit_plane`
/// hold an exit-plane code (see kExitRootFace) that coordinate is snapped
/// exactly onto the plane, as TA_B^rec does for the points it computes.
struct CutEntry {
    std::uint32_t node = 0;
    float t_entry = 0.0f;
    float t_exit = 0.0f;
    std::uint32_t entry_plane = kExitSegmentEnd;  ///< kExitSegmentEnd: no snapping
    std::uint32_t exit_plane = kExitSegmentEnd;   ///< kExitSegmentEnd: no snapping
};

/// The parameter t where `ray` meets the plane named by `exit_plane` (a split
/// plane or a root face); ray.tmax for kExitSegmentEnd; ±infinity or NaN when the
/// ray is parallel to the plane.
float exit_plane_t(const KdTree& tree, const Ray& ray, std::uint32_t exit_plane);

/// Continues TA_B^rec with its stack filled from a cut (§4.2.2): the entries are
/// processed front to back, each as a popped stack entry; termination follows
/// the same rule as closest_hit (stop before an entry whose t_entry lies beyond
/// the best hit by more than the tolerance). Entries with t_exit < t_entry or
/// outside [ray.tmin, ray.tmax] are still traversed (they may touch the
/// segment only at a point). Returns the same Hit as closest_hit when the cut
/// covers the segment.
Hit closest_hit_from_cut(const KdTree& tree, const Ray& ray,
                         std::span<const CutEntry> entries, TraversalCounters& counters);
/// Any-hit from a cut; `ignore` as in any_hit.
bool any_hit_from_cut(const KdTree& tree, const Ray& ray,
                      std::span<const CutEntry> entries, TraversalCounters& counters,
                      const IgnorePrims& ignore = {});
/// Records the traversal from a cut into `out` (cleared first): one root per
/// entry (a Termination record when never visited), then as record_traversal.
void record_from_cut(const KdTree& tree, const Ray& ray,
                     std::span<const CutEntry> entries, RecordMode mode,
                     TraversalTree& out, TraversalCounters& counters);

/// Rope traversal starting at leaf `leaf`, which the ray enters at t_entry
/// through face `entry_face` (2·axis + side of the leaf's cell; −1 if unknown or
/// inside the cell). The leaf is tested, then the ray follows the ropes. `best`
/// is the best hit so far (Hit{} for none) and is improved upon. Used to
/// continue an SLCTS leaf walk (§4.1).
Hit closest_hit_rope_from(const KdTree& tree, const Ray& ray, std::uint32_t leaf,
                          float t_entry, int entry_face, Hit best,
                          TraversalCounters& counters);
/// Any-hit version of closest_hit_rope_from.
bool any_hit_rope_from(const KdTree& tree, const Ray& ray, std::uint32_t leaf,
                       float t_entry, int entry_face, TraversalCounters& counters,
                       const IgnorePrims& ignore = {});

}  // namespace lcts
