#include "lcts/lcts/lcts.h"

#include <optional>
#include <vector>

#include "lcts/traverse/kd_traversal.h"

// Traversal from an LCTS: the paper's §4.2.2 (the stack filled from the cut,
// entry and exit points from the entries' planes), §4.3.2 (termination
// object) and §4.3.3 (initial leaf sequence, then ropes).

namespace lcts {

namespace {

constexpr std::size_t kChunk = 8;

struct CutRay {
    const KdTree& tree;
    const Ray& ray;
    detail::Frame root{};
    int entry_face = -1;
    detail::Tolerance tol{};

    // The start of every traversal from a cut: the ray's frame in the root
    // cell and its tolerance; false when the ray misses the tree's box.
    bool start() {
        if (!detail::root_frame(tree, ray, root, entry_face)) return false;
        tol = detail::make_tolerance(tree, ray);
        return true;
    }

    // Parameter and point of plane p as an entry's entry or exit.
    void at(std::uint32_t p, bool entry, float& t, Vec3& pt) const {
        detail::plane_crossing(tree, ray, root, tol.eps, p, entry, t, pt);
    }
};

// One query's counters, added to `total` when the query returns.
struct QueryCount {
    explicit QueryCount(TraversalCounters& total) : total(total) { c.rays = 1; }
    ~QueryCount() { total += c; }
    QueryCount(const QueryCount&) = delete;
    QueryCount& operator=(const QueryCount&) = delete;

    TraversalCounters& total;
    TraversalCounters c;
};

// §4.3.2: the termination object's hit, when the cut has one and the ray meets
// it before leaving the cell of its entry.
std::optional<Hit> termination_hit(const CutRay& cr, const Lcts& cut,
                                   TraversalCounters& c) {
    if (cut.termination_entry() == kNoEntry) return std::nullopt;
    const LctsEntry& e = cut.entries()[cut.termination_entry()];
    // Where the cells behind the exit plane begin for this ray (TA_B^rec's
    // entry of the next cell, which is earlier than the exit of this one)
    float t_next;
    Vec3 p;
    cr.at(e.exit_plane, is_kd_plane(e.exit_plane), t_next, p);
    ++c.intersections;
    float t;
    if (cr.tree.geometry().intersect(cut.termination_prim(), cr.ray, t) &&
        t < t_next - cr.tol.margin)
        return Hit{t, cut.termination_prim()};
    return std::nullopt;
}

int entry_face_of(const KdTree& tree, const Ray& ray, std::uint32_t plane,
                  int root_face) {
    if (!is_kd_plane(plane)) return root_face;
    const int k = tree.node(plane).axis();
    return 2 * k + (ray.dir[k] > 0.0f ? 0 : 1);
}

// Pushes entries [begin, end) as frames (first on top) and runs TA_B^rec.
template <class Visitor, class Recorder>
void run_entries(const CutRay& cr, const Lcts& cut, std::size_t begin, std::size_t end,
                 std::vector<std::uint32_t>& recs, const detail::Tolerance& tol,
                 Visitor& vis, Recorder& rec, TraversalCounters& c) {
    thread_local std::vector<detail::Frame> stack;
    const auto es = cut.entries();
    for (std::size_t i = begin; i < end; i += kChunk) {
        const std::size_t stop = std::min(end, i + kChunk);
        stack.clear();
        for (std::size_t q = stop; q-- > i;) {
            const LctsEntry& e = es[q];
            detail::Frame f;
            f.node = e.node;
            cr.at(e.entry_plane, true, f.ta, f.a);
            cr.at(e.exit_plane, false, f.tb, f.b);
            f.exit_plane = e.exit_plane;
            f.rec = recs.empty() ? kNoRecord : recs[q];
            stack.push_back(f);
        }
        if (vis.stop_before(stack.back().ta)) return;
        detail::traverse_stack(cr.tree, cr.ray, tol, stack, vis, rec, c);
        if constexpr (requires { vis.found; }) {
            if (vis.found) return;
        }
        if (!stack.empty()) return;  // stopped inside the chunk
    }
}

template <bool Record>
Hit closest_from_cut(const KdTree& tree, const Ray& ray, const Lcts& cut,
                     TraversalCounters& counters, TraversalTree* out, bool use_term,
                     LctsOutcome* outcome) {
    QueryCount q(counters);
    TraversalCounters& c = q.c;
    if (outcome) *outcome = LctsOutcome::Traversed;
    if constexpr (Record) out->clear();
    CutRay cr{tree, ray};
    if (!cr.start()) return Hit{};
    const auto es = cut.entries();
    thread_local std::vector<std::uint32_t> recs;
    recs.clear();

    if (use_term) {
        if (const std::optional<Hit> hit = termination_hit(cr, cut, c)) {
            if constexpr (Record) {
                const std::uint32_t ti = cut.termination_entry();
                for (std::size_t i = 0; i < es.size(); ++i) {
                    out->roots.push_back(static_cast<std::uint32_t>(out->nodes.size()));
                    out->nodes.push_back({es[i].node, es[i].exit_plane});
                    if (i <= ti) out->leaves.push_back(es[i].node);
                }
                out->hit = *hit;
            }
            if (outcome) *outcome = LctsOutcome::Termination;
            return *hit;
        }
    }

    detail::ClosestVisitor vis(tree, ray, cr.tol.margin, c);
    if constexpr (Record) {
        detail::TreeRecorder rec{*out};
        for (const LctsEntry& e : es) recs.push_back(rec.root(e.node, e.exit_plane));
        run_entries(cr, cut, 0, es.size(), recs, cr.tol, vis, rec, c);
        out->hit = vis.hit();
    } else {
        detail::NullRecorder rec;
        run_entries(cr, cut, 0, es.size(), recs, cr.tol, vis, rec, c);
    }
    return vis.hit();
}

}  // namespace

Hit closest_hit_lcts(const KdTree& tree, const Ray& ray, const Lcts& cut,
                     TraversalCounters& counters, bool use_termination,
                     LctsOutcome* outcome) {
    return closest_from_cut<false>(tree, ray, cut, counters, nullptr, use_termination,
                                   outcome);
}

Hit record_lcts(const KdTree& tree, const Ray& ray, const Lcts& cut, TraversalTree& out,
                TraversalCounters& counters, bool use_termination, LctsOutcome* outcome) {
    return closest_from_cut<true>(tree, ray, cut, counters, &out, use_termination,
                                  outcome);
}

void record_lcts_segment(const KdTree& tree, const Ray& ray, const Lcts& cut,
                         TraversalTree& out, TraversalCounters& counters) {
    QueryCount q(counters);
    out.clear();
    CutRay cr{tree, ray};
    if (!cr.start()) return;
    detail::FullSegmentVisitor vis;
    detail::TreeRecorder rec{out};
    std::vector<std::uint32_t> recs;
    recs.reserve(cut.size());
    for (const LctsEntry& e : cut.entries())
        recs.push_back(rec.root(e.node, e.exit_plane));
    run_entries(cr, cut, 0, cut.size(), recs, cr.tol, vis, rec, q.c);
}

bool any_hit_lcts(const KdTree& tree, const Ray& ray, const Lcts& cut,
                  TraversalCounters& counters, const IgnorePrims& ignore) {
    QueryCount q(counters);
    CutRay cr{tree, ray};
    if (!cr.start()) return false;
    detail::AnyVisitor vis{tree.geometry(), ray, tree, ignore, q.c};
    detail::NullRecorder rec;
    std::vector<std::uint32_t> recs;
    run_entries(cr, cut, 0, cut.size(), recs, cr.tol, vis, rec, q.c);
    return vis.found;
}

Hit closest_hit_slcts(const KdTree& tree, const Ray& ray, const Lcts& cut,
                      TraversalCounters& counters, bool use_termination,
                      LctsOutcome* outcome) {
    const std::size_t k = cut.initial_leaves();
    if (k == 0 || k == cut.size())
        return closest_hit_lcts(tree, ray, cut, counters, use_termination, outcome);
    QueryCount q(counters);
    TraversalCounters& c = q.c;
    if (outcome) *outcome = LctsOutcome::Traversed;
    CutRay cr{tree, ray};
    if (!cr.start()) return Hit{};
    if (use_termination) {
        if (const std::optional<Hit> hit = termination_hit(cr, cut, c)) {
            if (outcome) *outcome = LctsOutcome::Termination;
            return *hit;
        }
    }
    // Walk the SLCTS leaves but the last, then ropes from the last one
    detail::ClosestVisitor vis(tree, ray, cr.tol.margin, c);
    detail::NullRecorder rec;
    std::vector<std::uint32_t> recs;
    run_entries(cr, cut, 0, k - 1, recs, cr.tol, vis, rec, c);
    const LctsEntry& last = cut.entries()[k - 1];
    float te;
    Vec3 pe;
    cr.at(last.last_entry_plane, true, te, pe);
    if (!vis.stop_before(te)) {
        const int face = entry_face_of(tree, ray, last.last_entry_plane, cr.entry_face);
        detail::traverse_ropes(tree, ray, last.last, te, cr.root.tb, pe, face, false,
                               cr.tol, vis, c);
    }
    return vis.hit();
}

}  // namespace lcts
