#pragma once
// Patch-to-patch visibility from an HLCTS (Havran & Bittner 2000, §4.2, §5.1):
// the boundary segments of a link's shaft (every vertex of one polygon to every
// vertex of the other) are traced over their full length with traversal trees,
// matched into the cut of the kd-tree where their decisions stop agreeing, and
// the link's sample segments traverse from that cut. A refined link builds its
// cut from its parent's (§4.2.3): boundary segments it shares with the parent
// keep the parent's histories (case 2), new ones are traced from the parent's
// cut once and shared by all children of that parent (siblings meet at edge
// midpoints and centres, so most of their new boundary segments coincide). The
// answers are exactly the kd oracle's.

#include <memory>
#include <mutex>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/lcts/lcts.h"
#include "lcts/traverse/traversal_tree.h"
#include "lcts/visibility/oracle.h"

namespace lcts {

/// A boundary segment traced from a link's cut for its children (§4.2.3 case 1).
struct ChildSegment {
    Vec3 receiver, source;  ///< the segment's end points
    std::unique_ptr<TraversalTree> history;
};

/// A link's HLCTS with the boundary-segment histories it was built from.
/// Keeps its parent alive: histories shared with the parent stay valid while
/// this link may still be refined.
struct HlctsState final : OracleState, std::enable_shared_from_this<HlctsState> {
    std::shared_ptr<const HlctsState> parent;
    std::vector<Vec3> receiver, source;  ///< the link's polygon (or box) corners
    std::vector<Ray> rays;               ///< boundary segments, receiver-major
    std::vector<std::unique_ptr<TraversalTree>> traced;  ///< histories from the root
    Lcts cut;

    /// Segments traced from `cut` for children of this link, each once: the
    /// one part that grows after construction (under `children_mutex`; entries
    /// are never removed, so children may keep pointers to their histories).
    mutable std::vector<ChildSegment> child_segments;
    mutable std::mutex children_mutex;

    /// Heap bytes of the construction (not counting the parent or the
    /// segments traced later for children).
    std::size_t bytes() const;
};

class HlctsOracle final : public VisibilityOracle {
  public:
    /// Uses `tree` (not owned; must outlive the oracle). `flags` selects the
    /// §4.3 improvements (the termination object never applies: it needs a
    /// common eye).
    explicit HlctsOracle(const KdTree& tree, const LctsFlags& flags = {});

    VisibilityMethod method() const override { return VisibilityMethod::Hlcts; }
    /// Builds the link's HLCTS (refined from query.parent when it is an
    /// HlctsState of an enclosing link); a cut whose cells hold nothing but the
    /// link's two patches means fully visible without casting; otherwise every
    /// sample segment traverses from the cut.
    VisibilityAnswer query(const VisibilityQuery& query,
                           OracleCounters& counters) const override;
    /// The cut of the shaft spanned by the segments between the two boxes'
    /// corners, built when they are fewer than the query's segments (and at
    /// most kMaxBoundaryRays); a cut whose cells hold nothing but primitives
    /// every segment ignores means no segment is blocked, otherwise each segment
    /// traverses from the cut. With as many corner pairs as segments or more, each
    /// segment is traced from the root.
    void query_volumes(const VolumeQuery& query, std::span<std::uint8_t> blocked,
                       OracleCounters& counters) const override;
    /// The cut's entries as cells, in cut order.
    std::optional<OracleDetail> describe(const OracleState* state) const override;

    /// The HLCTS of a link (parent may be null), for tests and the viewer.
    std::shared_ptr<const HlctsState> build(const LinkPolygon& receiver,
                                            const LinkPolygon& source,
                                            const HlctsState* parent,
                                            OracleCounters& counters) const;

  private:
    /// The HLCTS of the shaft between two corner sets (convex polygons' vertices
    /// or boxes' corners): every corner of one to every corner of the other.
    std::shared_ptr<const HlctsState> build(std::span<const Vec3> receiver,
                                            std::span<const Vec3> source,
                                            const HlctsState* parent,
                                            OracleCounters& counters) const;
    /// True when every cell of the cut is a leaf holding only `ignored`
    /// primitives (or none): no segment can be blocked.
    bool cut_holds_only(const Lcts& cut, const IgnorePrims& ignored) const;

    const KdTree* m_tree;
    LctsFlags m_flags;
};

}  // namespace lcts
