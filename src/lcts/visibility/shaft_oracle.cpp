#include "lcts/visibility/shaft_oracle.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "lcts/geometry/polygon.h"
#include "lcts/geometry/primitives.h"
#include "lcts/geometry/segment_packet.h"

namespace lcts {
namespace {

// The plane a planar primitive's intersection routine uses, in double.
bool primitive_plane(const Geometry& g, std::uint32_t prim, Plane& plane) {
    switch (g.type(prim)) {
        case PrimType::Triangle: {
            const Triangle& t = g.triangle(prim);
            const Vec3d n = t.e1.cast<double>().cross(t.e2.cast<double>());
            if (n.squaredNorm() == 0.0) return false;
            plane.n = n.normalized();
            plane.d = plane.n.dot(t.v0.cast<double>());
            return true;
        }
        case PrimType::Polygon:
        case PrimType::Patch: {
            const Polygon& p = g.polygon(prim);
            plane.n = p.normal.cast<double>();
            plane.d = p.d;
            return true;
        }
        default:
            return false;
    }
}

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

}  // namespace

ShaftOracle::ShaftOracle(const KdTree& tree, ShaftKind kind)
    : m_tree(&tree), m_kind(kind) {
    // Rounding margin: far above float rounding of coordinates (~1e-7 relative),
    // far below any feature a scene resolves.
    const Aabb& b = tree.bounds();
    const double magnitude =
        b.empty() ? 1.0
                  : std::max(b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff()) +
                        b.extent().norm();
    m_margin = 1e-5 * magnitude;
}

ShaftCandidates ShaftOracle::candidates(const LinkPolygon& receiver,
                                        const LinkPolygon& source,
                                        OracleCounters& counters) const {
    collect(receiver, source, nullptr, counters);
    return scratch().lists;
}

void ShaftOracle::collect(const LinkPolygon& receiver, const LinkPolygon& source,
                          const ShaftCandidates* parent, OracleCounters& counters) const {
    const Geometry& g = m_tree->geometry();
    Scratch& s = scratch();
    Shaft& shaft = s.shaft;
    if (m_kind == ShaftKind::Polygon) {
        polygon_shaft_into(receiver.vertices, source.vertices, m_margin, shaft);
    } else {
        Aabb a, b;
        for (const Vec3& v : receiver.vertices) a.extend(v);
        for (const Vec3& v : source.vertices) b.extend(v);
        shaft = box_shaft(a, b, m_margin);
    }

    // Gather every primitive whose bounds are not outside the shaft: from the
    // parent's lists, or by one walk of the kd-tree classifying its cells,
    // each primitive taken once (the walk's stamp marks it).
    std::vector<std::uint32_t>& gathered = s.gathered;
    gathered.clear();
    if (parent != nullptr) {
        gathered = parent->blockers;
        gathered.insert(gathered.end(), parent->boundary.begin(), parent->boundary.end());
    } else {
        if (s.stamp.size() < g.size()) s.stamp.resize(g.size(), 0);
        if (++s.walk == 0) {  // wrapped: forget every stamp
            std::fill(s.stamp.begin(), s.stamp.end(), 0);
            s.walk = 1;
        }
        s.stack.clear();
        s.stack.push_back({KdTree::root(), m_tree->bounds(), false});
        while (!s.stack.empty()) {
            const WalkItem item = s.stack.back();
            s.stack.pop_back();
            ++counters.construction_steps;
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
    }

    ShaftCandidates& out = s.lists;
    out.blockers.clear();
    out.boundary.clear();
    for (std::uint32_t p : gathered) {
        if (receiver.lies_on(p) || source.lies_on(p)) continue;
        if (shaft.classify(g.bounds(p)) == ShaftSide::Outside) continue;
        // A planar primitive whose plane has both polygons on one side can be
        // met only at a segment's end point: a boundary candidate.
        Plane plane;
        if (primitive_plane(g, p, plane)) {
            double rlo, rhi, slo, shi;
            distance_range(receiver.vertices, plane, rlo, rhi);
            distance_range(source.vertices, plane, slo, shi);
            const bool above = std::min(rlo, slo) >= -m_margin;
            const bool below = std::max(rhi, shi) <= m_margin;
            if (above || below) {
                out.boundary.push_back(p);
                continue;
            }
        }
        out.blockers.push_back(p);
    }
}

bool ShaftOracle::blocks_whole_shaft(std::uint32_t prim, const LinkPolygon& receiver,
                                     const LinkPolygon& source) const {
    // A convex planar primitive that separates the two polygons by more than
    // the margin and contains, with the margin, the crossing of every boundary
    // segment with its plane contains the crossing of every segment between
    // the polygons (those crossings are the convex hull of the boundary ones).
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
    distance_range(receiver.vertices, plane, rlo, rhi);
    distance_range(source.vertices, plane, slo, shi);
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
    for (const Vec3& r : receiver.vertices) {
        for (const Vec3& s : source.vertices) {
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

VisibilityAnswer ShaftOracle::query(const VisibilityQuery& q,
                                    OracleCounters& counters) const {
    ++counters.links;
    const auto* parent = dynamic_cast<const ShaftCandidates*>(q.parent);
    collect(q.receiver, q.source, parent, counters);
    Scratch& s = scratch();
    const ShaftCandidates& lists = s.lists;
    const std::size_t candidates = lists.blockers.size() + lists.boundary.size();
    counters.state_entries += candidates;
    counters.state_bytes += sizeof(ShaftCandidates) + candidates * sizeof(std::uint32_t);
    VisibilityAnswer answer;
    if (q.want_state) answer.state = std::make_shared<ShaftCandidates>(lists);
    if (q.samples <= 0) {
        ++counters.links_without_rays;
        return answer;
    }
    // A convex blocker spanning the whole shaft: its corner segments are all
    // blocked by it (a cheap packet test) and the exact test confirms it.
    if (!lists.blockers.empty()) {
        std::vector<Ray>& corner = s.corner_segments;
        corner.clear();
        for (const Vec3& r : q.receiver.vertices)
            for (const Vec3& v : q.source.vertices)
                corner.push_back(Ray{r, v - r, 0.0f, 1.0f});
        s.corner_packets.resize((corner.size() + SegmentPacket::kWidth - 1) /
                                SegmentPacket::kWidth);
        for (std::size_t k = 0; k < s.corner_packets.size(); ++k)
            s.corner_packets[k].load(
                std::span<const Ray>(corner).subspan(k * SegmentPacket::kWidth));
    }
    for (std::uint32_t p : lists.blockers) {
        if (corners_all_blocked(p, s.corner_packets) &&
            blocks_whole_shaft(p, q.receiver, q.source)) {
            ++counters.links_without_rays;
            answer.visibility = 0.0f;
            return answer;
        }
    }

    const Geometry& g = m_tree->geometry();
    std::vector<BoundaryPlane>& boundary = s.boundary;
    boundary.clear();
    for (std::uint32_t p : lists.boundary) {
        BoundaryPlane b{p, {}};
        primitive_plane(g, p, b.plane);
        double rlo, rhi, slo, shi;
        distance_range(q.receiver.vertices, b.plane, rlo, rhi);
        distance_range(q.source.vertices, b.plane, slo, shi);
        // Orient the plane so both polygons lie on its positive side.
        double nearest = std::min(rlo, slo);
        if (nearest < -m_margin) {
            b.plane = {-b.plane.n, -b.plane.d};
            nearest = std::min(-rhi, -shi);
        }
        // No end point comes within the margin of the plane: never met.
        if (nearest > m_margin) continue;
        boundary.push_back(b);
    }
    // No candidate can meet a segment: fully visible without casting.
    if (lists.blockers.empty() && boundary.empty()) {
        ++counters.links_without_rays;
        return answer;
    }

    // The samples, eight at a time: each candidate is tested against the
    // lanes not yet blocked, in the order a per-segment loop would test them.
    const LinkSamples samples = link_samples(q);
    const std::size_t n = samples.segments.size();
    for (std::size_t first = 0; first < n; first += SegmentPacket::kWidth) {
        SegmentPacket packet;
        packet.load(samples.segments.subspan(first));
        std::uint32_t open = packet.lanes();
        for (std::uint32_t p : lists.blockers) {
            counters.intersections += static_cast<std::uint64_t>(std::popcount(open));
            open &= ~packet_hits(g, p, packet, open);
            if (open == 0) break;
        }
        for (const BoundaryPlane& bp : boundary) {
            if (open == 0) break;
            // Only segments with an end point within the margin of the plane.
            std::uint32_t near = 0;
            for (int i = 0; i < packet.count; ++i) {
                if ((open >> i & 1u) == 0) continue;
                const Ray& ray = samples.segments[first + static_cast<std::size_t>(i)];
                const Vec3d a = ray.org.cast<double>(), b = ray.at(1.0f).cast<double>();
                if (bp.plane.distance(a) <= m_margin || bp.plane.distance(b) <= m_margin)
                    near |= 1u << i;
            }
            if (near == 0) continue;
            counters.intersections += static_cast<std::uint64_t>(std::popcount(near));
            open &= ~packet_hits(g, bp.prim, packet, near);
        }
        for (int i = 0; i < packet.count; ++i)
            samples.blocked[first + static_cast<std::size_t>(i)] =
                (open >> i & 1u) ? 0 : 1;
    }
    counters.rays += static_cast<std::uint64_t>(q.samples);
    answer.visibility = weighted_visibility(samples.weight, samples.blocked);
    return answer;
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
