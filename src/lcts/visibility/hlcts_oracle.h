#pragma once
// Patch-to-patch visibility from an HLCTS (Havran & Bittner 2000, §4.2, §5.1):
// the boundary segments of a link's shaft (every vertex of one polygon to every
// vertex of the other) are taken down the kd-tree together, decision by
// decision, until their TA_B^rec decisions stop agreeing (Lcts::build_segments:
// the paper's cut, with no traversal tree recorded), and the link's sample
// segments walk that cut together, in packets tested by the exact packet
// kernel. A refined link builds its cut from its
// parent's (§4.2.3), its boundary segments starting at the parent's entries.
// The answers are exactly the kd oracle's.

#include <memory>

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
    /// common eye). `simd` false makes the packet walk take its scalar path,
    /// the one of CPUs without AVX2 (for tests).
    explicit HlctsOracle(const KdTree& tree, const LctsFlags& flags = {},
                         bool simd = true);

    VisibilityMethod method() const override { return VisibilityMethod::Hlcts; }
    /// Builds the link's HLCTS (refined from query.parent when it is an
    /// HlctsState of an enclosing link); a cut whose cells hold nothing but the
    /// link's two patches means fully visible without casting; otherwise the
    /// sample segments walk the cut together (any_hit_packets_from_cut).
    VisibilityAnswer query(const VisibilityQuery& query,
                           OracleCounters& counters) const override;
    /// The cut of the shaft spanned by the segments between the two boxes'
    /// corners, built when the corner pairs are fewer than the segments (the
    /// root cut otherwise); a cut whose cells hold nothing the segments can
    /// meet means no segment is blocked, otherwise the segments walk the cut
    /// together (any_hit_packets_from_cut).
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
    /// A state holding the root cut, shared.
    static std::shared_ptr<const HlctsState> root_state();
    /// The HLCTS of the shaft between two corner sets (convex polygons' vertices
    /// or boxes' corners): every corner of one to every corner of the other.
    std::shared_ptr<const HlctsState> build(std::span<const Vec3> receiver,
                                            std::span<const Vec3> source,
                                            const HlctsState* parent,
                                            OracleCounters& counters) const;
    /// Blocked flags of `segments` from `cut` (any_hit_packets_from_cut),
    /// counted as rays, steps and intersections into `counters`.
    void cast_from_cut(const Lcts& cut, std::span<const Ray> segments,
                       std::span<const IgnorePrims> ignore,
                       std::span<std::uint8_t> blocked, OracleCounters& counters) const;
    /// True when every cell of the cut is a leaf whose primitives are
    /// `ignored` or have both ends' corners `a`, `b` on one side of their plane
    /// (hull_misses_plane): no segment between the ends can be blocked.
    bool cut_holds_nothing_met(const Lcts& cut, const IgnorePrims& ignored,
                               std::span<const Vec3> a, std::span<const Vec3> b) const;

    const KdTree* m_tree;
    LctsFlags m_flags;
    bool m_simd;
    double m_margin;  // of hull_misses_plane (shaft_margin)
};

}  // namespace lcts
