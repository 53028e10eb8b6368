#include "lcts/visibility/shaft_oracle.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "lcts/geometry/polygon.h"
#include "lcts/geometry/primitives.h"
#include "lcts/geometry/segment_packet.h"

namespace lcts {
namespace {

// Signed distances of a polygon's vertices to `plane`: their range.
void distance_range(std::span<const Vec3> verts, const Plane& plane, double& lo,
                    double& hi) {
    lo = kInfinity;
    hi = -kInfinity;
    for (const Vec3& v : verts) {
        const double s = plane.distance(v.cast<double>());
        lo = std::min(lo, s);
        hi = std::max(hi, s);
    }
}

// Oriented plane of a boundary candidate: both link polygons lie on the side
// n·x − d >= −margin.
struct BoundaryPlane {
    std::uint32_t prim;
    Plane plane;
};

// A kd node still to classify, with its cell.
struct WalkItem {
    std::uint32_t node;
    Aabb cell;
    bool inside;
};

// Per-thread working storage of a query, reused from link to link so a query
// allocates nothing once warm (but the state it returns).
struct Scratch {
    Shaft shaft;
    std::vector<WalkItem> stack;
    std::vector<std::uint32_t> gathered;
    std::vector<std::uint32_t> stamp;  // per primitive: the walk that gathered it
    std::uint32_t walk = 0;
    ShaftCandidates lists;
    std::vector<BoundaryPlane> boundary;
    std::vector<Vec3d> corners;
    std::vector<std::pair<Vec3d, double>> edges;
    std::vector<Ray> corner_segments;
    std::vector<SegmentPacket> corner_packets;
};

Scratch& scratch() {
    thread_local Scratch s;
    return s;
}

// Kd cells a volume query's shaft walk may classify per segment before it
// gives up for tracing: a third of the cells one segment's traversal visits
// in the 10⁵-polygon room, where 16 cells a segment gave the least time of
// 16 and 48 (docs/design-notes.md, "Clustering").
constexpr std::uint64_t kWalkStepsPerSegment = 16;

}  // namespace

ShaftOracle::ShaftOracle(const KdTree& tree, ShaftKind kind)
    : m_tree(&tree), m_kind(kind), m_margin(shaft_margin(tree.bounds())) {}

ShaftCandidates ShaftOracle::candidates(const LinkPolygon& receiver,
                                        const LinkPolygon& source,
                                        OracleCounters& counters,
                                        const OracleState* parent, Shaft* shaft) const {
    collect(receiver, source, dynamic_cast<const ShaftCandidates*>(parent), counters);
    if (shaft != nullptr) *shaft = scratch().shaft;
    return scratch().lists;
}

void ShaftOracle::collect(const LinkPolygon& receiver, const LinkPolygon& source,
                          const ShaftCandidates* parent, OracleCounters& counters) const {
    Scratch& s = scratch();
    if (m_kind == ShaftKind::Polygon) {
        polygon_shaft_into(receiver.vertices, source.vertices, m_margin, s.shaft);
    } else {
        Aabb a, b;
        for (const Vec3& v : receiver.vertices) a.extend(v);
        for (const Vec3& v : source.vertices) b.extend(v);
        s.shaft = box_shaft(a, b, m_margin);
    }
    gather(parent, counters, std::numeric_limits<std::uint64_t>::max());
    sort_candidates(receiver.vertices, source.vertices,
                    IgnorePrims(receiver.prim, receiver.twin, source.prim, source.twin));
}

bool ShaftOracle::gather(const ShaftCandidates* parent, OracleCounters& counters,
                         std::uint64_t budget) const {
    // Every primitive whose bounds are not outside the shaft: from the
    // parent's lists, or by one walk of the kd-tree classifying its cells,
    // each primitive taken once (the walk's stamp marks it).
    const Geometry& g = m_tree->geometry();
    Scratch& s = scratch();
    const Shaft& shaft = s.shaft;
    std::vector<std::uint32_t>& gathered = s.gathered;
    gathered.clear();
    if (parent != nullptr) {
        gathered = parent->blockers;
        gathered.insert(gathered.end(), parent->boundary.begin(), parent->boundary.end());
        return true;
    }
    if (s.stamp.size() < g.size()) s.stamp.resize(g.size(), 0);
    if (++s.walk == 0) {  // wrapped: forget every stamp
        std::fill(s.stamp.begin(), s.stamp.end(), 0);
        s.walk = 1;
    }
    s.stack.clear();
    s.stack.push_back({KdTree::root(), m_tree->bounds(), false});
    std::uint64_t steps = 0;
    while (!s.stack.empty()) {
        if (++steps > budget) {
            counters.construction_steps += budget;
            return false;
        }
        const WalkItem item = s.stack.back();
        s.stack.pop_back();
        const KdNode& node = m_tree->node(item.node);
        bool inside = item.inside;
        if (!inside) {
            const ShaftSide side = shaft.classify(item.cell);
            if (side == ShaftSide::Outside) continue;
            inside = side == ShaftSide::Inside;
        }
        if (node.is_leaf()) {
            for (std::uint32_t p : m_tree->leaf_prims(item.node)) {
                if (s.stamp[p] == s.walk) continue;
                s.stamp[p] = s.walk;
                gathered.push_back(p);
            }
            continue;
        }
        Aabb left = item.cell, right = item.cell;
        left.hi[node.axis()] = node.split();
        right.lo[node.axis()] = node.split();
        s.stack.push_back({node.right_child(), right, inside});
        s.stack.push_back({item.node + 1, left, inside});
    }
    counters.construction_steps += steps - 1;
    return true;
}

void ShaftOracle::sort_candidates(std::span<const Vec3> a, std::span<const Vec3> b,
                                  const IgnorePrims& skip) const {
    const Geometry& g = m_tree->geometry();
    Scratch& s = scratch();
    ShaftCandidates& out = s.lists;
    out.blockers.clear();
    out.boundary.clear();
    for (std::uint32_t p : s.gathered) {
        if (skip.contains(p)) continue;
        if (s.shaft.classify(g.bounds(p)) == ShaftSide::Outside) continue;
        // A planar primitive whose plane has both ends on one side can be met
        // only at a segment's end point: a boundary candidate.
        Plane plane;
        if (primitive_plane(g, p, plane)) {
            double alo, ahi, blo, bhi;
            distance_range(a, plane, alo, ahi);
            distance_range(b, plane, blo, bhi);
            const bool above = std::min(alo, blo) >= -m_margin;
            const bool below = std::max(ahi, bhi) <= m_margin;
            if (above || below) {
                out.boundary.push_back(p);
                continue;
            }
        }
        out.blockers.push_back(p);
    }
}

bool ShaftOracle::blocks_whole_shaft(std::uint32_t prim, std::span<const Vec3> ends_a,
                                     std::span<const Vec3> ends_b) const {
    // A convex planar primitive that separates the two ends by more than the
    // margin and contains, with the margin, the crossing of every boundary
    // segment (corner of one end to corner of the other) with its plane
    // contains the crossing of every segment between the ends (those crossings
    // are the convex hull of the boundary ones).
    const Geometry& g = m_tree->geometry();
    Plane plane;
    if (!primitive_plane(g, prim, plane)) return false;
    Scratch& scratch_storage = scratch();
    std::vector<Vec3d>& corners = scratch_storage.corners;
    corners.clear();
    if (g.type(prim) == PrimType::Triangle) {
        const Triangle& t = g.triangle(prim);
        const Vec3d v0 = t.v0.cast<double>();
        corners.push_back(v0);
        corners.push_back(v0 + t.e1.cast<double>());
        corners.push_back(v0 + t.e2.cast<double>());
    } else {
        const auto verts = g.polygon_vertices(prim);
        if (!is_convex_polygon(verts, plane.n)) return false;
        for (const Vec3& v : verts) corners.push_back(v.cast<double>());
    }
    double rlo, rhi, slo, shi;
    distance_range(ends_a, plane, rlo, rhi);
    distance_range(ends_b, plane, slo, shi);
    const bool separates =
        (rlo > m_margin && shi < -m_margin) || (slo > m_margin && rhi < -m_margin);
    if (!separates) return false;
    // Inward edge normals of the convex primitive, in its plane.
    const Vec3d centroid = [&] {
        Vec3d c = Vec3d::Zero();
        for (const Vec3d& v : corners) c += v;
        return Vec3d(c / static_cast<double>(corners.size()));
    }();
    std::vector<std::pair<Vec3d, double>>& edges = scratch_storage.edges;
    edges.clear();
    for (std::size_t i = 0; i < corners.size(); ++i) {
        const Vec3d a = corners[i], b = corners[(i + 1) % corners.size()];
        Vec3d m = plane.n.cross(b - a);
        if (m.squaredNorm() == 0.0) continue;
        m.normalize();
        if (m.dot(centroid - a) < 0.0) m = -m;
        edges.emplace_back(m, m.dot(a));
    }
    for (const Vec3& r : ends_a) {
        for (const Vec3& s : ends_b) {
            const Vec3d p = r.cast<double>(), q = s.cast<double>();
            const double sp = plane.distance(p), sq = plane.distance(q);
            const Vec3d x = p + (sp / (sp - sq)) * (q - p);
            for (const auto& [m, d] : edges)
                if (m.dot(x) - d <= m_margin) return false;
        }
    }
    return true;
}

bool ShaftOracle::corners_all_blocked(std::uint32_t prim,
                                      std::span<const SegmentPacket> corners) const {
    for (const SegmentPacket& packet : corners)
        if (packet_hits(m_tree->geometry(), prim, packet, packet.lanes()) !=
            packet.lanes())
            return false;
    return true;
}

bool ShaftOracle::spanned(std::span<const Vec3> a, std::span<const Vec3> b) const {
    // A convex blocker spanning the whole shaft: its corner segments are all
    // blocked by it (a cheap packet test) and the exact test confirms it.
    Scratch& s = scratch();
    if (s.lists.blockers.empty()) return false;
    std::vector<Ray>& corner = s.corner_segments;
    corner.clear();
    for (const Vec3& r : a)
        for (const Vec3& v : b) corner.push_back(Ray{r, v - r, 0.0f, 1.0f});
    s.corner_packets.resize((corner.size() + SegmentPacket::kWidth - 1) /
                            SegmentPacket::kWidth);
    for (std::size_t k = 0; k < s.corner_packets.size(); ++k)
        s.corner_packets[k].load(
            std::span<const Ray>(corner).subspan(k * SegmentPacket::kWidth));
    for (std::uint32_t p : s.lists.blockers)
        if (corners_all_blocked(p, s.corner_packets) && blocks_whole_shaft(p, a, b))
            return true;
    return false;
}

void ShaftOracle::near_boundary(std::span<const Vec3> a, std::span<const Vec3> b) const {
    const Geometry& g = m_tree->geometry();
    Scratch& s = scratch();
    s.boundary.clear();
    for (std::uint32_t p : s.lists.boundary) {
        BoundaryPlane bp{p, {}};
        primitive_plane(g, p, bp.plane);
        double alo, ahi, blo, bhi;
        distance_range(a, bp.plane, alo, ahi);
        distance_range(b, bp.plane, blo, bhi);
        // Orient the plane so both ends lie on its positive side.
        double nearest = std::min(alo, blo);
        if (nearest < -m_margin) {
            bp.plane = {-bp.plane.n, -bp.plane.d};
            nearest = std::min(-ahi, -bhi);
        }
        // No end point comes within the margin of the plane: never met.
        if (nearest > m_margin) continue;
        s.boundary.push_back(bp);
    }
}

void ShaftOracle::test_segments(std::span<const Ray> segments,
                                std::span<const IgnorePrims> ignore,
                                std::span<std::uint8_t> blocked,
                                OracleCounters& counters) const {
    // Eight at a time: each candidate is tested against the lanes not yet
    // blocked (and not ignoring it), in the order a per-segment loop would
    // test them.
    const Geometry& g = m_tree->geometry();
    const Scratch& s = scratch();
    // The lanes of the packet at `first` whose segment ignores `p`.
    auto ignoring = [&](std::size_t first, int count, std::uint32_t p) {
        std::uint32_t lanes = 0;
        if (ignore.empty()) return lanes;
        for (int i = 0; i < count; ++i)
            if (ignore[first + static_cast<std::size_t>(i)].contains(p)) lanes |= 1u << i;
        return lanes;
    };
    for (std::size_t first = 0; first < segments.size(); first += SegmentPacket::kWidth) {
        SegmentPacket packet;
        packet.load(segments.subspan(first));
        std::uint32_t open = packet.lanes();
        for (std::uint32_t p : s.lists.blockers) {
            const std::uint32_t active = open & ~ignoring(first, packet.count, p);
            counters.intersections += static_cast<std::uint64_t>(std::popcount(active));
            open &= ~packet_hits(g, p, packet, active);
            if (open == 0) break;
        }
        for (const BoundaryPlane& bp : s.boundary) {
            if (open == 0) break;
            // Only segments with an end point within the margin of the plane.
            std::uint32_t near = 0;
            for (int i = 0; i < packet.count; ++i) {
                if ((open >> i & 1u) == 0) continue;
                const Ray& ray = segments[first + static_cast<std::size_t>(i)];
                const Vec3d a = ray.org.cast<double>(), b = ray.at(1.0f).cast<double>();
                if (bp.plane.distance(a) <= m_margin || bp.plane.distance(b) <= m_margin)
                    near |= 1u << i;
            }
            near &= ~ignoring(first, packet.count, bp.prim);
            if (near == 0) continue;
            counters.intersections += static_cast<std::uint64_t>(std::popcount(near));
            counters.end_plane_tests += static_cast<std::uint64_t>(std::popcount(near));
            open &= ~packet_hits(g, bp.prim, packet, near);
        }
        for (int i = 0; i < packet.count; ++i)
            blocked[first + static_cast<std::size_t>(i)] = (open >> i & 1u) ? 0 : 1;
    }
    counters.rays += segments.size();
}

VisibilityAnswer ShaftOracle::query(const VisibilityQuery& q,
                                    OracleCounters& counters) const {
    collect(q.receiver, q.source, dynamic_cast<const ShaftCandidates*>(q.parent),
            counters);
    return answer(q, counters);
}

VisibilityAnswer ShaftOracle::query_with(const VisibilityQuery& q,
                                         const ShaftCandidates& lists, const Shaft& shaft,
                                         OracleCounters& counters) const {
    Scratch& s = scratch();
    s.shaft = shaft;
    s.lists.blockers = lists.blockers;
    s.lists.boundary = lists.boundary;
    return answer(q, counters);
}

VisibilityAnswer ShaftOracle::answer(const VisibilityQuery& q,
                                     OracleCounters& counters) const {
    ++counters.links;
    const ShaftCandidates& lists = scratch().lists;
    const std::size_t candidates = lists.blockers.size() + lists.boundary.size();
    counters.state_entries += candidates;
    counters.state_bytes += sizeof(ShaftCandidates) + candidates * sizeof(std::uint32_t);
    VisibilityAnswer answer;
    if (q.want_state) answer.state = std::make_shared<ShaftCandidates>(lists);
    if (q.samples <= 0) {
        ++counters.links_without_rays;
        return answer;
    }
    if (spanned(q.receiver.vertices, q.source.vertices)) {
        ++counters.links_without_rays;
        answer.visibility = 0.0f;
        return answer;
    }
    near_boundary(q.receiver.vertices, q.source.vertices);
    // No candidate can meet a segment: fully visible without casting.
    if (lists.blockers.empty() && scratch().boundary.empty()) {
        ++counters.links_without_rays;
        return answer;
    }
    const LinkSamples samples = link_samples(q);
    test_segments(samples.segments, {}, samples.blocked, counters);
    const VisibilityAnswer sampled =
        visibility_from_samples(q, samples.weight, samples.blocked);
    answer.visibility = sampled.visibility;
    answer.effective_samples = sampled.effective_samples;
    return answer;
}

void ShaftOracle::query_volumes(const VolumeQuery& q, std::span<std::uint8_t> blocked,
                                OracleCounters& counters) const {
    Scratch& s = scratch();
    s.shaft = box_shaft(q.receiver_box, q.source_box, m_margin);
    // The walk may take what tracing the segments would take; beyond that
    // (a shaft across much of the scene) each segment is traced instead.
    const std::uint64_t budget = kWalkStepsPerSegment * q.segments.size();
    if (!gather(nullptr, counters, budget)) {
        trace_volume_segments(*m_tree, q, blocked, counters);
        return;
    }
    ++counters.links;
    const Aabb::Corners a = q.receiver_box.corners(), b = q.source_box.corners();
    sort_candidates(a.view(), b.view(), ignored_by_all(q));
    counters.state_entries += s.lists.blockers.size() + s.lists.boundary.size();
    const std::span<std::uint8_t> flags = blocked.first(q.segments.size());
    if (spanned(a.view(), b.view())) {
        ++counters.links_without_rays;
        std::fill(flags.begin(), flags.end(), std::uint8_t{1});
        return;
    }
    near_boundary(a.view(), b.view());
    if (s.lists.blockers.empty() && s.boundary.empty()) {
        ++counters.links_without_rays;
        std::fill(flags.begin(), flags.end(), std::uint8_t{0});
        return;
    }
    test_segments(q.segments, q.ignore, flags, counters);
}

std::optional<OracleDetail> ShaftOracle::describe(const OracleState* state) const {
    const auto* s = dynamic_cast<const ShaftCandidates*>(state);
    if (s == nullptr) return std::nullopt;
    OracleDetail d;
    for (std::uint32_t p : s->blockers)
        d.primitives.push_back({p, DetailPrimitiveRole::Blocker});
    for (std::uint32_t p : s->boundary)
        d.primitives.push_back({p, DetailPrimitiveRole::Boundary});
    return d;
}

}  // namespace lcts
