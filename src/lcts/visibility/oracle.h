#pragma once
// The visibility oracle: the share of a link's unoccluded form factor that no
// other primitive blocks, estimated from sample segments between two convex
// planar polygons. Every backend (kd, embree, rope, shaft, hlcts) implements
// this one interface, casts the same segments (link_segments below), weighs
// them alike (segment_weights) and so returns the same answer for the same
// link. Backends may keep per-link state (an HLCTS, a shaft candidate list) and
// receive the parent link's state when the solver refines a link, so a child
// query can start from its parent's work or be decided without casting rays.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/traverse/counters.h"
#include "lcts/traverse/traverse.h"
#include "lcts/util/enum_names.h"

namespace lcts {

/// The oracle backends. Names (for the CLI and stats) via method_name().
enum class VisibilityMethod : std::uint8_t {
    Kd,      ///< one TA_B^rec any-hit query per segment
    Embree,  ///< Embree 3 occlusion queries, 16 coherent segments at a time
    Rope,    ///< one rope-traversal any-hit query per segment
    Shaft,   ///< shaft culling: candidate lists from the kd-tree, culled per child
    Hlcts,   ///< traversal from the link's HLCTS, refined from the parent link's
};

/// The CLI and stats names of the methods.
inline constexpr NameTable<VisibilityMethod, 5> kVisibilityMethodNames{{
    {VisibilityMethod::Kd, "kd"},
    {VisibilityMethod::Embree, "embree"},
    {VisibilityMethod::Rope, "rope"},
    {VisibilityMethod::Shaft, "shaft"},
    {VisibilityMethod::Hlcts, "hlcts"},
}};

/// "kd", "embree", "rope", "shaft", "hlcts".
std::string_view method_name(VisibilityMethod method);
/// The method called `name` (as method_name prints it), or nullopt.
std::optional<VisibilityMethod> parse_method(std::string_view name);

/// One end of a link: a convex planar polygon (3 or more vertices, in order,
/// non-zero area) lying on scene primitive `prim`. `twin` is a primitive back
/// to back with `prim` at the same place (the other side of a thin panel made
/// of two one-sided faces; back_to_back_twins), or kNoPrimitive. Segment
/// queries ignore both by id (no epsilon offsets). The span must outlive the
/// query.
struct LinkPolygon {
    std::span<const Vec3> vertices;
    std::uint32_t prim = kNoPrimitive;
    std::uint32_t twin = kNoPrimitive;

    /// True when `p` is the primitive the polygon lies on or its twin.
    bool lies_on(std::uint32_t p) const { return p == prim || p == twin; }
};

/// Opaque per-link backend state (e.g. an HLCTS or a shaft candidate list).
/// Immutable once returned; shared by a link and, during refinement, its
/// children's queries. Released when the last link holding it goes.
class OracleState {
  public:
    virtual ~OracleState() = default;
};
using OracleStatePtr = std::shared_ptr<const OracleState>;

/// A visibility query for the link receiver ← source.
struct VisibilityQuery {
    LinkPolygon receiver;
    LinkPolygon source;
    int samples = 16;        ///< segments to cast, >= 1
    std::uint64_t seed = 0;  ///< per-link seed of the sample pattern
    /// State of the link this one was refined from (null for a top-level link).
    const OracleState* parent = nullptr;
    /// False when the solver will never refine this link (the oracle need not
    /// build state for it).
    bool want_state = true;
    /// When not empty (size >= samples): receives each sample segment's
    /// blocked flag (1: blocked) where the oracle casts them; left as it is
    /// when the answer is decided without rays (visibility 0 or 1).
    std::span<std::uint8_t> blocked_out;
};

/// The answer: the visibility of the link in [0, 1] (weighted_visibility of its
/// segments) and the backend's state for this link (null when the backend
/// keeps none).
struct VisibilityAnswer {
    float visibility = 1.0f;
    /// The segments' effective number (Σw)²/Σw² of their weights (all of
    /// them when every weight is 0); 0 when decided without segments.
    double effective_samples = 0.0;
    OracleStatePtr state;
};

/// A visibility query between two volumes (the ends of a cluster link): the
/// caller's own segments, each with the primitives its end points lie on.
/// Every segment runs from a point of `receiver_box` (t = 0) to a point of
/// `source_box` (t = 1), so all lie in the convex hull of the two boxes: the
/// shaft the shaft and hlcts backends build for them.
struct VolumeQuery {
    Aabb receiver_box, source_box;
    std::span<const Ray> segments;
    std::span<const IgnorePrims> ignore;  ///< one per segment
};

/// The primitives every segment of `query` ignores (at most four: those of
/// its first segment that all the others ignore too).
IgnorePrims ignored_by_all(const VolumeQuery& query);

/// Work counters, summed by the caller (integers, so order-independent).
struct OracleCounters {
    std::uint64_t links = 0;               ///< queries answered
    std::uint64_t rays = 0;                ///< segments cast
    std::uint64_t traversal_steps = 0;     ///< acceleration-structure nodes visited
    std::uint64_t intersections = 0;       ///< ray–primitive tests
    /// Of those, tests against planar primitives whose plane has both ends
    /// of the link on one side, which a segment can meet only at an end
    /// point (the shaft oracle's boundary candidates; 0 for other oracles).
    std::uint64_t end_plane_tests = 0;
    std::uint64_t links_without_rays = 0;  ///< queries decided without casting
    std::uint64_t boundary_rays = 0;       ///< shaft boundary segments traced (hlcts)
    /// Work building per-link state: kd nodes visited by boundary segments
    /// (hlcts) or kd cells classified against shafts (shaft); not in
    /// traversal_steps, which counts the sample segments only.
    std::uint64_t construction_steps = 0;
    std::uint64_t state_entries = 0;  ///< HLCTS entries or shaft candidates built
    std::uint64_t state_bytes = 0;    ///< bytes of per-link state built

    OracleCounters& operator+=(const OracleCounters& o) {
        links += o.links;
        rays += o.rays;
        traversal_steps += o.traversal_steps;
        intersections += o.intersections;
        end_plane_tests += o.end_plane_tests;
        links_without_rays += o.links_without_rays;
        boundary_rays += o.boundary_rays;
        construction_steps += o.construction_steps;
        state_entries += o.state_entries;
        state_bytes += o.state_bytes;
        return *this;
    }
};

/// What a kd cell of an oracle detail holds.
enum class DetailCellKind : std::uint8_t {
    Interior = 0,  ///< an interior kd node (traversal continues below it)
    Leaf = 1,      ///< a leaf with primitives
    Empty = 2,     ///< an empty leaf, or a unified run of empty leaves
};

/// A kd cell an oracle based its answer on: `box` is the cell's box (a
/// unified run of empty leaves spans its first and last leaf); `node` the kd
/// node and `last` the run's last leaf (= node otherwise).
struct DetailCell {
    Aabb box;
    std::uint32_t node = 0, last = 0;
    DetailCellKind kind = DetailCellKind::Interior;
};

/// Why a primitive is in an oracle detail.
enum class DetailPrimitiveRole : std::uint8_t {
    Blocker = 0,   ///< meets the shaft's interior: tested against every segment
    Boundary = 1,  ///< lies in a supporting plane of the shaft: tested near it only
};

struct DetailPrimitive {
    std::uint32_t prim = kNoPrimitive;
    DetailPrimitiveRole role = DetailPrimitiveRole::Blocker;
};

/// What an oracle based one link's answer on, in a form that needs no
/// knowledge of the oracle: the kd cells its sample segments start from (an
/// HLCTS cut, in cut order) or the primitives they are tested against (shaft
/// candidates, blockers first). An oracle reports cells or primitives, never
/// both (a link without candidates has neither).
struct OracleDetail {
    std::vector<DetailCell> cells;
    std::vector<DetailPrimitive> primitives;
};

/// A visibility backend. query() and describe() are const and thread-safe; all
/// per-call work is counted into the caller's `counters`.
class VisibilityOracle {
  public:
    virtual ~VisibilityOracle() = default;
    virtual VisibilityMethod method() const = 0;
    virtual VisibilityAnswer query(const VisibilityQuery& query,
                                   OracleCounters& counters) const = 0;
    /// Sets blocked[i] (blocked.size() >= query.segments.size()) to 1 when a
    /// primitive not in query.ignore[i] meets segment i, else to 0; counts one
    /// link and its segments. For the same segments every kd-based backend
    /// sets the same flags.
    virtual void query_volumes(const VolumeQuery& query, std::span<std::uint8_t> blocked,
                               OracleCounters& counters) const = 0;
    /// The detail behind `state`, a state this oracle returned; nullopt for
    /// backends without per-link state and for a null or foreign state.
    virtual std::optional<OracleDetail> describe(const OracleState* state) const {
        (void)state;
        return std::nullopt;
    }
};

/// Builds the backend `method` over `geometry`. `tree` is the kd-tree over the
/// same geometry for kd-based backends; when null they build (and own) one
/// with the default preset. Both references must outlive the oracle.
std::unique_ptr<VisibilityOracle> make_visibility_oracle(VisibilityMethod method,
                                                         const Geometry& geometry,
                                                         const KdTree* tree = nullptr);

// ---- The shared sample pattern ----------------------------------------------

/// The point of a convex polygon at unit-square coordinates (u, v) in [0,1)²,
/// uniform by area: u picks a fan triangle from vertex 0 by area and is
/// rescaled, then (u', v) map uniformly onto that triangle. Areas and the point
/// are computed in double and rounded once, so any scale float represents
/// samples alike.
Vec3 sample_convex_polygon(std::span<const Vec3> vertices, float u, float v);

/// The `n` stratified points of convex polygon `vertices`, written to `out`
/// (size >= n): the rank-1 lattice x = (i+½)/n, y = i·φ mod 1 with the
/// Cranley–Patterson shift (shift_u, shift_v), mapped as sample_convex_polygon
/// maps, the fan areas computed once per call.
void polygon_sample_points(std::span<const Vec3> vertices, int n, double shift_u,
                           double shift_v, std::span<Vec3> out);

/// The `n` sample segments of a link, written to `out` (size >= n): segment i
/// runs from a receiver point (org, t = 0) to a source point (t = 1) with
/// tmin = 0, tmax = 1. Both point sets are polygon_sample_points with shifts
/// drawn from `seed`; source points are paired through the permutation
/// i ↦ i·p mod n (p coprime to n) so receiver and source strata are not
/// correlated. Same inputs → same segments, for every backend.
void link_segments(const LinkPolygon& receiver, const LinkPolygon& source, int n,
                   std::uint64_t seed, std::span<Ray> out);

/// Each segment's weight in the link's visibility, written to `weight` (size
/// >= segments.size()): the point-to-point form-factor kernel
/// cos θ_r · cos θ_s / r² of its end points, and 0 when an end point lies on
/// or behind the other polygon's front side. Front sides are the right-hand
/// normals of the vertex orders (the receiver's must face the source and the
/// source's the receiver for a link to carry energy). Weighting by the kernel
/// makes the visibility the blocked share of the form factor rather than of
/// the polygons' areas: sample pairs that cannot see each other whatever lies
/// between them, such as floor points under a block for a link from the
/// block's side face, do not count as blocked.
void segment_weights(const LinkPolygon& receiver, const LinkPolygon& source,
                     std::span<const Ray> segments, std::span<double> weight);

/// A link's visibility from its segments' weights and blocked flags (non-zero:
/// blocked): Σ weight of the unblocked segments / Σ weight, summed in index
/// order so every backend gets the same float; the unblocked fraction of the
/// segments when every weight is 0.
float weighted_visibility(std::span<const double> weight,
                          std::span<const std::uint8_t> blocked);

/// The answer for a link whose segments were cast (no state): the
/// weighted_visibility of the samples' flags, which are also copied to
/// q.blocked_out when it is set, and the weights' effective number. What every
/// backend's ray path ends with.
VisibilityAnswer visibility_from_samples(const VisibilityQuery& q,
                                         std::span<const double> weight,
                                         std::span<const std::uint8_t> blocked);

/// A link's sample segments with their weights, in per-thread buffers that
/// live until the thread's next call: link_segments and segment_weights for
/// query `q`, and a `blocked` array of the same size, zeroed.
struct LinkSamples {
    std::span<const Ray> segments;
    std::span<const double> weight;
    std::span<std::uint8_t> blocked;
};
LinkSamples link_samples(const VisibilityQuery& q);

/// The primitives the query's segments ignore: both ends' and their twins.
inline IgnorePrims ignored_primitives(const VisibilityQuery& q) {
    return {q.receiver.prim, q.receiver.twin, q.source.prim, q.source.twin};
}

/// Casts the query's sample segments, one `occluded(ray, ignore, counters)`
/// call each (`ignore`: ignored_primitives), and returns their
/// visibility_from_samples; adds the rays, traversal steps and intersection
/// tests to `counters`. The shared loop of the backends that trace every
/// segment.
template <class Occluded>
VisibilityAnswer cast_link_segments(const VisibilityQuery& q, OracleCounters& counters,
                                    Occluded&& occluded) {
    const LinkSamples s = link_samples(q);
    const IgnorePrims ignore = ignored_primitives(q);
    TraversalCounters tc;
    for (std::size_t i = 0; i < s.segments.size(); ++i)
        s.blocked[i] = occluded(s.segments[i], ignore, tc) ? 1 : 0;
    counters.rays += static_cast<std::uint64_t>(q.samples);
    counters.traversal_steps += tc.steps;
    counters.intersections += tc.intersections;
    return visibility_from_samples(q, s.weight, s.blocked);
}

/// The volume query's segments cast one `occluded(ray, ignore, counters)` call
/// each, flags into `blocked`; adds one link, the rays, traversal steps and
/// intersection tests to `counters`. The volume counterpart of
/// cast_link_segments.
template <class Occluded>
void cast_volume_segments(const VolumeQuery& q, std::span<std::uint8_t> blocked,
                          OracleCounters& counters, Occluded&& occluded) {
    TraversalCounters tc;
    for (std::size_t i = 0; i < q.segments.size(); ++i)
        blocked[i] = occluded(q.segments[i], q.ignore[i], tc) ? 1 : 0;
    ++counters.links;
    counters.rays += q.segments.size();
    counters.traversal_steps += tc.steps;
    counters.intersections += tc.intersections;
}

/// The volume query's segments, each traced from the root of `tree` by one
/// TA_B^rec any-hit query (cast_volume_segments with any_hit): what the
/// shaft and hlcts backends fall back to where their shaft would not pay.
void trace_volume_segments(const KdTree& tree, const VolumeQuery& q,
                           std::span<std::uint8_t> blocked, OracleCounters& counters);

/// SplitMix64 step: a well-mixed 64-bit value from `state`, which advances.
inline std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/// A float in [0, 1) from the top 24 bits of a SplitMix64 step.
inline float uniform_float(std::uint64_t& state) {
    return static_cast<float>(splitmix64(state) >> 40) * 0x1.0p-24f;
}

}  // namespace lcts
