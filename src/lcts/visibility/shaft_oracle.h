#pragma once
// Visibility by shaft culling (Haines & Wallace 1991/1994): the primitives that
// can block a link are collected once by classifying kd-tree cells against the
// link's shaft, each refined link culls its parent's list, and sample segments
// are tested against those candidates only. The answers are exactly those of
// the kd oracle: a primitive is dropped only when no sample segment of the
// link can meet it, even in floating point.

#include <cstdint>
#include <vector>

#include "lcts/geometry/segment_packet.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/shaft/shaft.h"
#include "lcts/visibility/oracle.h"

namespace lcts {

/// Which shaft bounds the candidates.
enum class ShaftKind : std::uint8_t {
    Box,      ///< Haines–Wallace box shaft between the two polygons' boxes
    Polygon,  ///< the convex hull of the two polygons (tighter)
};

/// A link's candidate list, kept as the link's oracle state.
struct ShaftCandidates final : OracleState {
    /// Primitives whose bounds meet the shaft's interior: tested per segment.
    std::vector<std::uint32_t> blockers;
    /// Planar primitives lying in a supporting plane of the shaft (a wall the
    /// link touches): a segment can meet one only where an end point lies on
    /// its plane, so it is tested only for segments with an end within the
    /// rounding margin of that plane.
    std::vector<std::uint32_t> boundary;
};

class ShaftOracle final : public VisibilityOracle {
  public:
    /// Uses `tree` (not owned; must outlive the oracle).
    ShaftOracle(const KdTree& tree, ShaftKind kind);

    VisibilityMethod method() const override { return VisibilityMethod::Shaft; }
    /// Builds (or culls from query.parent) the candidate list; no candidates
    /// → fully visible and a single convex blocker spanning the whole shaft →
    /// fully occluded, both without casting; otherwise tests every segment
    /// against the candidates. The state holds the candidate lists.
    VisibilityAnswer query(const VisibilityQuery& query,
                           OracleCounters& counters) const override;
    /// The same for the segments of a volume query, with the box shaft of
    /// its two boxes (their convex hull) built afresh: every primitive is a
    /// candidate but those all segments ignore, each skipped by the segments
    /// that ignore it. A shaft whose
    /// walk would classify more kd cells than tracing the segments visits
    /// (16 a segment) is given up: each segment is traced instead.
    void query_volumes(const VolumeQuery& query, std::span<std::uint8_t> blocked,
                       OracleCounters& counters) const override;
    /// The candidates as primitives: the blockers, then the boundary ones.
    std::optional<OracleDetail> describe(const OracleState* state) const override;

    /// The candidate lists of a link, culled from `parent` when it is the
    /// state a shaft oracle over the same tree returned for a link containing
    /// this one (else gathered afresh): for tests, the viewer and the view
    /// factors' shadows. `shaft`, when not null, receives the shaft they were
    /// culled by.
    ShaftCandidates candidates(const LinkPolygon& receiver, const LinkPolygon& source,
                               OracleCounters& counters,
                               const OracleState* parent = nullptr,
                               Shaft* shaft = nullptr) const;
    /// What query(q, counters) answers, from the lists and the shaft that
    /// candidates() returned for the same pair (in any order), so they are
    /// not gathered and built again.
    VisibilityAnswer query_with(const VisibilityQuery& q, const ShaftCandidates& lists,
                                const Shaft& shaft, OracleCounters& counters) const;

  private:
    // query's answer from this thread's scratch shaft and lists.
    VisibilityAnswer answer(const VisibilityQuery& q, OracleCounters& counters) const;
    // The link's candidate lists, into this thread's scratch lists.
    void collect(const LinkPolygon& receiver, const LinkPolygon& source,
                 const ShaftCandidates* parent, OracleCounters& counters) const;
    // Every primitive whose bounds meet this thread's shaft, from the parent's
    // lists or by one walk of the kd-tree, into this thread's gathered list;
    // false (and the list unfinished) when the walk would classify more than
    // `budget` cells.
    bool gather(const ShaftCandidates* parent, OracleCounters& counters,
                std::uint64_t budget) const;
    // Sorts the gathered primitives but `skip` into blockers and boundary
    // candidates of the shaft between the point sets `a` and `b` (polygon
    // vertices or box corners).
    void sort_candidates(std::span<const Vec3> a, std::span<const Vec3> b,
                         const IgnorePrims& skip) const;
    // True when one blocker of this thread's lists spans the whole shaft
    // between `a` and `b`.
    bool spanned(std::span<const Vec3> a, std::span<const Vec3> b) const;
    // The boundary candidates that some end point comes near, their planes
    // oriented with both ends in front, into this thread's scratch.
    void near_boundary(std::span<const Vec3> a, std::span<const Vec3> b) const;
    // Tests `segments` against this thread's candidates; `ignore` is empty
    // (ignore nothing) or one list per segment. Writes `blocked`.
    void test_segments(std::span<const Ray> segments, std::span<const IgnorePrims> ignore,
                       std::span<std::uint8_t> blocked, OracleCounters& counters) const;
    // Every corner-to-corner segment (in `corners`) meets `prim`: the cheap
    // first test of a blocker spanning the shaft.
    bool corners_all_blocked(std::uint32_t prim,
                             std::span<const SegmentPacket> corners) const;
    bool blocks_whole_shaft(std::uint32_t prim, std::span<const Vec3> ends_a,
                            std::span<const Vec3> ends_b) const;

    const KdTree* m_tree;
    ShaftKind m_kind;
    double m_margin;  ///< rounding margin in scene units
};

}  // namespace lcts
