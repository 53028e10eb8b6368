#pragma once
// Longest common traversal sequences (Havran & Bittner 2000, §4).
//
// An Lcts is the hierarchical LCTS of a convex shaft: the cut of the kd-tree at
// which the traversal decisions of the shaft's boundary rays stop agreeing
// (§4.2.2), built by a parallel constrained depth-first search over their
// traversal trees, or refined for a sub-shaft from the parent's cut (§4.2.3).
// Its initial run of leaf entries is the simple LCTS (§4.1). Improvements of
// §4.3 (unification of empty leaves, termination object, initial leaf sequence)
// can each be switched off.
//
// Exactness. The paper's argument — boundary rays agree, so every ray inside the
// shaft agrees — holds in exact arithmetic when the agreeing rays also share the
// entry and exit planes of the node (the plane crossings of the shaft are the
// convex hull of the boundary rays' crossings). The builder therefore descends
// into a node only when, for both the entry and the exit point, either the
// coordinate on the split axis is the same number for every ray (a point snapped
// onto a plane of that axis), or the hull of the boundary rays' coordinates lies
// on one side of the split by more than the traversal tolerance plus a
// floating-point margin. Everywhere else the cut simply stops earlier (at worst
// at the root, which is plain TA_B^rec). Traversal from the cut uses the same
// engine, visitor and termination rule as closest_hit, so for every ray inside
// the shaft the answer equals closest_hit's.

#include <cstdint>
#include <span>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/traverse/counters.h"
#include "lcts/traverse/traversal_tree.h"

namespace lcts {

inline constexpr std::uint32_t kNoEntry = 0xffffffffu;
/// The most boundary rays an Lcts is built from.
inline constexpr std::size_t kMaxBoundaryRays = 64;

/// Switches for the improvements of §4.3 (each can be turned off for ablation).
struct LctsFlags {
    bool unify_empty = true;            ///< §4.3.1: runs of empty leaves → one entry
    bool termination_object = true;     ///< §4.3.2: frusta (one eye) only
    bool initial_leaf_sequence = true;  ///< §4.3.3: copy the parent's first k leaves
};

/// One entry of a cut, in the order rays inside the shaft meet them. Planes use
/// the exit-plane codes of traversal_tree.h (kd node id, kExitRootFace + f,
/// kExitSegmentEnd = the segment's start or end inside the root box).
struct LctsEntry {
    std::uint32_t node = 0;  ///< kd node (the first leaf of a unified run)
    std::uint32_t last = 0;  ///< last leaf of a unified run (= node otherwise)
    std::uint32_t entry_plane = kExitSegmentEnd;
    std::uint32_t exit_plane = kExitSegmentEnd;
    std::uint32_t last_entry_plane = kExitSegmentEnd;  ///< entry plane of `last`
    bool leaf = false;
    bool empty = false;     ///< a leaf without primitives (or a run of them)
    std::uint32_t ptr = 0;  ///< offset of this entry's history pointers
};

/// A boundary ray's traversal history for Lcts::build.
struct HistoryRef {
    const TraversalTree* history = nullptr;
    /// -1: recorded from the parent cut (record_lcts), or from the root
    /// (record_traversal) when there is no parent. >= 0: this ray is boundary ray
    /// number parent_slot of the parent; its history is reached through the
    /// parent entries' pointers (§4.2.3 case 2) and `history` must be the one
    /// the parent was built from.
    int parent_slot = -1;
};

/// A hierarchical LCTS (cut of the kd-tree) with, per entry, one pointer into
/// each boundary ray's traversal history.
class Lcts {
  public:
    /// The root cut: valid for any ray; traversal from it is plain TA_B^rec.
    static Lcts root_cut();

    /// Builds the cut of the shaft spanned by `rays` (1 <= n <= kMaxBoundaryRays boundary
    /// rays, histories[i] belonging to rays[i], recorded in RecordMode::ClosestHit or
    /// FullSegment) — §4.2.2 without a parent, §4.2.3 with one. The sub-shaft must
    /// lie inside the parent's shaft. Histories and parent are borrowed: they must
    /// stay alive while the result is refined further (traversal does not need
    /// them). Never fails: where coherence cannot be proven the cut stops earlier.
    /// Throws std::invalid_argument when sizes mismatch or n is out of range.
    static Lcts build(const KdTree& tree, std::span<const Ray> rays,
                      std::span<const HistoryRef> histories, const Lcts* parent,
                      const LctsFlags& flags);

    /// The cut `build` makes from FullSegment histories of `rays`, made without
    /// recording them: every boundary segment's TA_B^rec decisions are taken
    /// together, node by node, and only down to the cut, which is as far as the
    /// constrained search of §4.2.2 reads the histories. With a parent (a cut
    /// of an enclosing shaft made by build_segments) the segments start from
    /// the parent's entries as traversal from a cut starts them (§4.2.3).
    /// Adds one step per segment and node decided to `counters`. The result
    /// holds no history pointers (arity 0). Throws std::invalid_argument when
    /// n is out of range.
    static Lcts build_segments(const KdTree& tree, std::span<const Ray> rays,
                               const Lcts* parent, const LctsFlags& flags,
                               TraversalCounters& counters);

    std::span<const LctsEntry> entries() const { return m_entries; }
    std::size_t size() const { return m_entries.size(); }
    /// History pointers per entry: the number of boundary rays, 0 for a cut
    /// made by build_segments.
    int arity() const { return m_n; }
    /// The boundary rays' histories, in build order.
    std::span<const TraversalTree* const> histories() const { return m_histories; }
    /// History record of boundary ray j at entry i (kNoRecord: not reached).
    std::uint32_t pointer(std::size_t i, int j) const {
        return m_ptrs[m_entries[i].ptr + static_cast<std::size_t>(j)];
    }
    /// k of §4.3.3: the number of leaf entries at the start (the SLCTS length).
    std::size_t initial_leaves() const { return m_initial_leaves; }
    /// Entry of the termination object's cell (§4.3.2), or kNoEntry.
    std::uint32_t termination_entry() const { return m_term_entry; }
    /// The termination object, or kNoPrimitive.
    std::uint32_t termination_prim() const { return m_term_prim; }
    /// True when every entry is an empty leaf: no ray of the shaft hits anything.
    bool known_empty() const;
    /// True when the cut is the root alone (no coherence was found).
    bool trivial() const {
        return m_entries.size() == 1 && !m_entries[0].leaf &&
               m_entries[0].node == KdTree::root();
    }
    /// Number of leaf entries (unified runs count once).
    std::size_t leaf_entries() const;

  private:
    std::vector<LctsEntry> m_entries;
    std::vector<std::uint32_t> m_ptrs;
    std::vector<const TraversalTree*> m_histories;
    int m_n = 0;
    std::size_t m_initial_leaves = 0;
    std::uint32_t m_term_entry = kNoEntry;
    std::uint32_t m_term_prim = kNoPrimitive;

    friend class LctsBuilder;
};

/// How an LCTS query was answered (for the coherence picture and statistics).
enum class LctsOutcome : std::uint8_t {
    Traversed,    ///< traversal from the cut (or SLCTS walk and ropes)
    Termination,  ///< the termination object answered without traversal
};

/// Closest hit of `ray`, which must lie inside the cut's shaft, by TA_B^rec
/// started from the cut (§4.2.2: stack filled from the entries, entry and exit
/// points from their planes). Equals closest_hit(tree, ray). `use_termination`
/// enables the §4.3.2 shortcut; `outcome`, when given, says how it was answered.
Hit closest_hit_lcts(const KdTree& tree, const Ray& ray, const Lcts& cut,
                     TraversalCounters& counters, bool use_termination = true,
                     LctsOutcome* outcome = nullptr);

/// As closest_hit_lcts, and records the ray's traversal history from the cut
/// into `out` (cleared first; one root per entry) so that the ray can be a
/// boundary ray of a sub-shaft (HistoryRef with parent_slot -1, parent `cut`).
Hit record_lcts(const KdTree& tree, const Ray& ray, const Lcts& cut, TraversalTree& out,
                TraversalCounters& counters, bool use_termination = true,
                LctsOutcome* outcome = nullptr);

/// Records the traversal of segment `ray` (inside the cut's shaft) from the cut
/// over its whole length, testing no primitive (RecordMode::FullSegment), into
/// `out` (cleared first; one root per entry): the history of a new boundary ray
/// of a patch-to-patch sub-shaft (HistoryRef with parent_slot -1, parent `cut`).
void record_lcts_segment(const KdTree& tree, const Ray& ray, const Lcts& cut,
                         TraversalTree& out, TraversalCounters& counters);

/// Any-hit from the cut (for segments inside the shaft); equals any_hit.
bool any_hit_lcts(const KdTree& tree, const Ray& ray, const Lcts& cut,
                  TraversalCounters& counters, const IgnorePrims& ignore = {});

/// Closest hit through the SLCTS (§4.1): the cut's initial leaf sequence is
/// walked without any interior step, then the ray continues by ropes from its
/// last leaf. Without an initial leaf sequence this is closest_hit. Equals
/// closest_hit(tree, ray) for rays inside the shaft.
Hit closest_hit_slcts(const KdTree& tree, const Ray& ray, const Lcts& cut,
                      TraversalCounters& counters, bool use_termination = true,
                      LctsOutcome* outcome = nullptr);

}  // namespace lcts
