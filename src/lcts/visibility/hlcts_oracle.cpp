#include "lcts/visibility/hlcts_oracle.h"

#include <algorithm>

#include "lcts/traverse/traverse.h"

namespace lcts {
namespace {

// Index of `p` among `corners` (exact equality: a child element shares the
// very same float corner with its parent), or -1.
int corner_index(const std::vector<Vec3>& corners, const Vec3& p) {
    for (std::size_t i = 0; i < corners.size(); ++i)
        if (corners[i] == p) return static_cast<int>(i);
    return -1;
}

std::size_t tree_bytes(const TraversalTree& t) {
    return sizeof(TraversalTree) + t.nodes.size() * sizeof(TraversalTreeNode) +
           (t.roots.size() + t.leaves.size()) * sizeof(std::uint32_t);
}

// The history of `ray` (from r to s) traced from `parent`'s cut: the one a
// sibling traced already, else traced now and kept in the parent. Adds a
// newly traced segment's work to `tc`, `boundary_rays` and `bytes`.
const TraversalTree& child_segment(const KdTree& tree, const HlctsState& parent,
                                   const Ray& ray, const Vec3& r, const Vec3& s,
                                   TraversalCounters& tc, std::uint64_t& boundary_rays,
                                   std::uint64_t& bytes) {
    const std::lock_guard lock(parent.children_mutex);
    for (const ChildSegment& c : parent.child_segments)
        if (c.receiver == r && c.source == s) return *c.history;
    auto history = std::make_unique<TraversalTree>();
    record_lcts_segment(tree, ray, parent.cut, *history, tc);
    ++boundary_rays;
    bytes += sizeof(ChildSegment) + tree_bytes(*history);
    parent.child_segments.push_back({r, s, std::move(history)});
    return *parent.child_segments.back().history;
}

}  // namespace

std::size_t HlctsState::bytes() const {
    std::size_t b = sizeof(*this) + (receiver.size() + source.size()) * sizeof(Vec3) +
                    rays.size() * sizeof(Ray);
    for (const auto& t : traced) b += tree_bytes(*t);
    b += cut.size() * (sizeof(LctsEntry) + cut.arity() * sizeof(std::uint32_t));
    return b;
}

HlctsOracle::HlctsOracle(const KdTree& tree, const LctsFlags& flags)
    : m_tree(&tree), m_flags(flags) {
    m_flags.termination_object = false;
}

std::shared_ptr<const HlctsState> HlctsOracle::build(const LinkPolygon& receiver,
                                                     const LinkPolygon& source,
                                                     const HlctsState* parent,
                                                     OracleCounters& counters) const {
    return build(receiver.vertices, source.vertices, parent, counters);
}

std::shared_ptr<const HlctsState> HlctsOracle::build(std::span<const Vec3> receiver,
                                                     std::span<const Vec3> source,
                                                     const HlctsState* parent,
                                                     OracleCounters& counters) const {
    auto state = std::make_shared<HlctsState>();
    state->receiver.assign(receiver.begin(), receiver.end());
    state->source.assign(source.begin(), source.end());
    const std::size_t n = state->receiver.size() * state->source.size();
    if (n > kMaxBoundaryRays) {
        state->cut = Lcts::root_cut();  // plain TA_B^rec for such links
        return state;
    }
    if (parent != nullptr) state->parent = parent->shared_from_this();

    TraversalCounters tc;
    std::uint64_t boundary_rays = 0, child_segment_bytes = 0;
    std::vector<HistoryRef> histories;
    for (const Vec3& r : state->receiver) {
        for (const Vec3& s : state->source) {
            const Ray ray{r, s - r, 0.0f, 1.0f};
            state->rays.push_back(ray);
            // §4.2.3 case 2: a boundary segment of the parent keeps its history.
            if (parent != nullptr) {
                const int i = corner_index(parent->receiver, r);
                const int j = corner_index(parent->source, s);
                if (i >= 0 && j >= 0) {
                    const int slot = i * static_cast<int>(parent->source.size()) + j;
                    histories.push_back({parent->cut.histories()[slot], slot});
                    continue;
                }
            }
            if (parent != nullptr) {
                histories.push_back({&child_segment(*m_tree, *parent, ray, r, s, tc,
                                                    boundary_rays, child_segment_bytes),
                                     -1});
                continue;
            }
            auto history = std::make_unique<TraversalTree>();
            record_traversal(*m_tree, ray, RecordMode::FullSegment, *history, tc);
            ++boundary_rays;
            histories.push_back({history.get(), -1});
            state->traced.push_back(std::move(history));
        }
    }
    state->cut = Lcts::build(*m_tree, state->rays, histories,
                             parent != nullptr ? &parent->cut : nullptr, m_flags);
    counters.boundary_rays += boundary_rays;
    counters.construction_steps += tc.steps;
    counters.state_bytes += child_segment_bytes;
    return state;
}

bool HlctsOracle::cut_holds_only(const Lcts& cut, const IgnorePrims& ignored) const {
    for (const LctsEntry& e : cut.entries()) {
        if (!e.leaf) return false;
        if (e.empty) continue;
        for (std::uint32_t p : m_tree->leaf_prims(e.node))
            if (!ignored.contains(p)) return false;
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
    if (q.samples <= 0 || cut_holds_only(state->cut, ignored_primitives(q))) {
        ++counters.links_without_rays;
        return answer;
    }
    answer.visibility = cast_link_segments(
        q, counters,
        [&](const Ray& ray, const IgnorePrims& ignore, TraversalCounters& tc) {
            return any_hit_lcts(*m_tree, ray, state->cut, tc, ignore);
        });
    return answer;
}

void HlctsOracle::query_volumes(const VolumeQuery& q, std::span<std::uint8_t> blocked,
                                OracleCounters& counters) const {
    const Aabb::Corners r = q.receiver_box.corners(), s = q.source_box.corners();
    // A cut costs a full traversal per boundary segment and has no children
    // to serve: built only where it needs fewer traversals than it saves.
    if (r.count * s.count >= q.segments.size()) {
        trace_volume_segments(*m_tree, q, blocked, counters);
        return;
    }
    const std::shared_ptr<const HlctsState> state =
        build(r.view(), s.view(), nullptr, counters);
    counters.state_entries += state->cut.size();
    counters.state_bytes += state->bytes();
    if (cut_holds_only(state->cut, ignored_by_all(q))) {
        ++counters.links;
        ++counters.links_without_rays;
        std::fill_n(blocked.begin(), q.segments.size(), std::uint8_t{0});
        return;
    }
    cast_volume_segments(
        q, blocked, counters,
        [&](const Ray& ray, const IgnorePrims& ignore, TraversalCounters& tc) {
            return any_hit_lcts(*m_tree, ray, state->cut, tc, ignore);
        });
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
