#pragma once
// Patch-to-patch visibility from an HLCTS (Havran & Bittner 2000, §4.2, §5.1):
// the boundary segments of a link's shaft (every vertex of one polygon to every
// vertex of the other) are taken down the kd-tree together, decision by
// decision, until their TA_B^rec decisions stop agreeing (Lcts::build_segments:
// the paper's cut, with no traversal tree recorded), and the link's sample
// segments traverse from that cut. A refined link builds its cut from its
// parent's (§4.2.3), its boundary segments starting at the parent's entries.
// The answers are exactly the kd oracle's.

#include <memory>
#include <vector>

#include "lcts/kdtree/kdtree.h"
#include "lcts/lcts/lcts.h"
#include "lcts/visibility/oracle.h"

namespace lcts {

/// A link's HLCTS: all a refined link needs of it is the cut.
struct HlctsState final : OracleState {
    Lcts cut;

    /// Heap bytes of the state.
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
