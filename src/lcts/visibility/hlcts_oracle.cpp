#include "lcts/visibility/hlcts_oracle.h"

#include <algorithm>
#include <array>

#include "lcts/lcts/cut_packets.h"
#include "lcts/shaft/shaft.h"
#include "lcts/traverse/traverse.h"

namespace lcts {

std::size_t HlctsState::bytes() const {
    return sizeof(*this) + cut.size() * sizeof(LctsEntry);
}

HlctsOracle::HlctsOracle(const KdTree& tree, const LctsFlags& flags, bool simd)
    : m_tree(&tree),
      m_flags(flags),
      m_simd(simd),
      m_margin(shaft_margin(tree.bounds())) {}

std::shared_ptr<const HlctsState> HlctsOracle::build(const LinkPolygon& receiver,
                                                     const LinkPolygon& source,
                                                     const HlctsState* parent,
                                                     OracleCounters& counters) const {
    return build(receiver.vertices, source.vertices, parent, counters);
}

std::shared_ptr<const HlctsState> HlctsOracle::root_state() {
    static const std::shared_ptr<const HlctsState> root = [] {
        auto state = std::make_shared<HlctsState>();
        state->cut = Lcts::root_cut();
        return state;
    }();
    return root;
}

std::shared_ptr<const HlctsState> HlctsOracle::build(std::span<const Vec3> receiver,
                                                     std::span<const Vec3> source,
                                                     const HlctsState* parent,
                                                     OracleCounters& counters) const {
    const std::size_t n = receiver.size() * source.size();
    if (n == 0 || n > kMaxBoundaryRays) return root_state();
    auto state = std::make_shared<HlctsState>();
    std::array<Ray, kMaxBoundaryRays> rays;
    std::size_t i = 0;
    for (const Vec3& r : receiver)
        for (const Vec3& s : source) rays[i++] = Ray{r, s - r, 0.0f, 1.0f};
    TraversalCounters tc;
    state->cut =
        Lcts::build_segments(*m_tree, std::span(rays.data(), n),
                             parent != nullptr ? &parent->cut : nullptr, m_flags, tc);
    counters.boundary_rays += n;
    counters.construction_steps += tc.steps;
    return state;
}

bool HlctsOracle::cut_holds_nothing_met(const Lcts& cut, const IgnorePrims& ignored,
                                        std::span<const Vec3> a,
                                        std::span<const Vec3> b) const {
    for (const LctsEntry& e : cut.entries()) {
        if (!e.leaf) return false;
        if (e.empty) continue;
        for (std::uint32_t p : m_tree->leaf_prims(e.node))
            if (!ignored.contains(p) &&
                !hull_misses_plane(m_tree->geometry(), p, a, b, m_margin))
                return false;
    }
    return true;
}

VisibilityAnswer HlctsOracle::query(const VisibilityQuery& q,
                                    OracleCounters& counters) const {
    ++counters.links;
    const auto* parent = dynamic_cast<const HlctsState*>(q.parent);
    std::shared_ptr<const HlctsState> state =
        build(q.receiver, q.source, parent, counters);
    counters.state_entries += state->cut.size();
    counters.state_bytes += state->bytes();
    VisibilityAnswer answer;
    if (q.want_state) answer.state = state;
    const IgnorePrims ignore = ignored_primitives(q);
    if (q.samples <= 0 || cut_holds_nothing_met(state->cut, ignore, q.receiver.vertices,
                                                q.source.vertices)) {
        ++counters.links_without_rays;
        return answer;
    }
    const LinkSamples s = link_samples(q);
    cast_from_cut(state->cut, s.segments, std::span(&ignore, 1), s.blocked, counters);
    const VisibilityAnswer sampled = visibility_from_samples(q, s.weight, s.blocked);
    answer.visibility = sampled.visibility;
    answer.effective_samples = sampled.effective_samples;
    return answer;
}

void HlctsOracle::query_volumes(const VolumeQuery& q, std::span<std::uint8_t> blocked,
                                OracleCounters& counters) const {
    const Aabb::Corners r = q.receiver_box.corners(), s = q.source_box.corners();
    // A cut costs its boundary segments' walk and a cluster link has no
    // children to pass it on to: where the corner pairs are as many as the
    // segments or more, the segments walk from the root instead.
    const std::shared_ptr<const HlctsState> state =
        r.count * s.count >= q.segments.size()
            ? root_state()
            : build(r.view(), s.view(), nullptr, counters);
    counters.state_entries += state->cut.size();
    counters.state_bytes += state->bytes();
    ++counters.links;
    if (cut_holds_nothing_met(state->cut, ignored_by_all(q), r.view(), s.view())) {
        ++counters.links_without_rays;
        std::fill_n(blocked.begin(), q.segments.size(), std::uint8_t{0});
        return;
    }
    cast_from_cut(state->cut, q.segments, q.ignore, blocked, counters);
}

void HlctsOracle::cast_from_cut(const Lcts& cut, std::span<const Ray> segments,
                                std::span<const IgnorePrims> ignore,
                                std::span<std::uint8_t> blocked,
                                OracleCounters& counters) const {
    TraversalCounters tc;
    any_hit_packets_from_cut(*m_tree, cut, segments, ignore, blocked, tc, m_simd);
    counters.rays += tc.rays;
    counters.traversal_steps += tc.steps;
    counters.intersections += tc.intersections;
}

std::optional<OracleDetail> HlctsOracle::describe(const OracleState* state) const {
    const auto* h = dynamic_cast<const HlctsState*>(state);
    if (h == nullptr) return std::nullopt;
    OracleDetail d;
    for (const LctsEntry& e : h->cut.entries()) {
        DetailCell c;
        c.node = e.node;
        c.last = e.last;
        c.box = m_tree->cell(e.node);
        if (e.last != e.node) c.box.extend(m_tree->leaf_cell(e.last));
        const KdNode& kd = m_tree->node(e.node);
        c.kind = !kd.is_leaf()         ? DetailCellKind::Interior
                 : kd.leaf_count() > 0 ? DetailCellKind::Leaf
                                       : DetailCellKind::Empty;
        d.cells.push_back(c);
    }
    return d;
}

}  // namespace lcts
