#pragma once
// Internal: the traversal engines shared by closest_hit, any_hit, the rope
// traversal, traversal-tree recording and traversal from a cut. Not part of the
// public API; templates on a leaf visitor and a recorder so the plain queries
// compile without any recording code.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/kdtree/kdtree.h"
#include "lcts/traverse/counters.h"
#include "lcts/traverse/traversal_tree.h"
#include "lcts/traverse/traverse.h"

namespace lcts::detail {

/// Tolerances of one query. `eps` (world units) makes plane decisions
/// conservative: a point within eps of a split plane counts as on it, and then
/// both children are visited. `margin` (t units) delays termination: the search
/// stops only when the best hit lies more than `margin` before the next cell's
/// entry, so hits computed with rounding error near a cell boundary are still
/// compared with the primitives of the next cell.
struct Tolerance {
    float eps;
    float margin;
};

inline Tolerance make_tolerance(const KdTree& tree, const Ray& ray) {
    const Aabb& b = tree.bounds();
    float scale = ray.org.cwiseAbs().maxCoeff();
    if (!b.empty())
        scale = std::max({scale, b.lo.cwiseAbs().maxCoeff(), b.hi.cwiseAbs().maxCoeff()});
    const float eps = scale * 0x1p-18f;
    const float dmax = ray.dir.cwiseAbs().maxCoeff();
    const float margin = dmax > 0.0f ? 4.0f * eps / dmax : kInfinity;
    return {eps, margin};
}

/// org + t·dir, leaving coordinates with dir == 0 exactly at org (no inf·0).
inline Vec3 point_at(const Ray& ray, float t) {
    Vec3 p;
    for (int k = 0; k < 3; ++k)
        p[k] = ray.dir[k] == 0.0f ? ray.org[k] : ray.org[k] + t * ray.dir[k];
    return p;
}

/// point_at(ray, t) with coordinate k set to s exactly (a point on a plane).
inline Vec3 point_on_plane(const Ray& ray, float t, int k, float s) {
    Vec3 p = point_at(ray, t);
    p[k] = s;
    return p;
}

/// Parameter interval in which the ray lies within eps of the plane x_k = s
/// (lo <= hi). Only for dir[k] != 0; a ray parallel to the plane is within eps
/// of it everywhere or nowhere.
struct SlabInterval {
    float lo, hi;
};

inline SlabInterval plane_slab(const Ray& ray, int k, float s, float eps) {
    const float t0 = (s - eps - ray.org[k]) / ray.dir[k];
    const float t1 = (s + eps - ray.org[k]) / ray.dir[k];
    return t0 <= t1 ? SlabInterval{t0, t1} : SlabInterval{t1, t0};
}

/// A stack entry of TA_B^rec: node, entry/exit parameters and points, the exit
/// plane of the node's cell, and the node's record (when recording).
struct Frame {
    std::uint32_t node;
    float ta, tb;
    Vec3 a, b;
    std::uint32_t exit_plane;
    std::uint32_t rec;
};

/// The segment inside the root box: false when it misses. Fills the root frame
/// (points clamped into the box) and the root entry face (−1 when the segment
/// starts inside the box).
inline bool root_frame(const KdTree& tree, const Ray& ray, float eps, Frame& f,
                       int& entry_face) {
    if (tree.bounds().empty()) return false;
    // Clip against the box grown by eps: a hit on the box's faces computed with
    // rounding may lie just outside it.
    Aabb box = tree.bounds();
    box.lo.array() -= eps;
    box.hi.array() += eps;
    float t0 = ray.tmin, t1 = ray.tmax;
    std::uint32_t exit = kExitSegmentEnd;
    entry_face = -1;
    for (int k = 0; k < 3; ++k) {
        if (ray.dir[k] == 0.0f) {
            if (!(ray.org[k] >= box.lo[k] && ray.org[k] <= box.hi[k])) return false;
            continue;
        }
        const float inv = 1.0f / ray.dir[k];
        float tn = (box.lo[k] - ray.org[k]) * inv;
        float tf = (box.hi[k] - ray.org[k]) * inv;
        int near_face = 2 * k, far_face = 2 * k + 1;
        if (ray.dir[k] < 0.0f) {
            std::swap(tn, tf);
            std::swap(near_face, far_face);
        }
        if (tn > t0) {
            t0 = tn;
            entry_face = near_face;
        }
        if (tf < t1) {
            t1 = tf;
            exit = kExitRootFace + static_cast<std::uint32_t>(far_face);
        }
    }
    if (!(t0 <= t1)) return false;
    f.node = KdTree::root();
    f.ta = t0;
    f.tb = t1;
    f.a = point_at(ray, t0).cwiseMax(tree.bounds().lo).cwiseMin(tree.bounds().hi);
    f.b = point_at(ray, t1).cwiseMax(tree.bounds().lo).cwiseMin(tree.bounds().hi);
    f.exit_plane = exit;
    f.rec = kNoRecord;
    return true;
}

/// root_frame with the query's own tolerance (make_tolerance).
inline bool root_frame(const KdTree& tree, const Ray& ray, Frame& f, int& entry_face) {
    return root_frame(tree, ray, make_tolerance(tree, ray).eps, f, entry_face);
}

/// Parameter `t` and point `p` where `ray` enters (`entry`) or leaves plane
/// code `plane` as the entry or exit of a cut entry, as TA_B^rec computes them:
/// a split plane is entered where the ray enters the plane's eps-slab and left
/// where it leaves it; a root face or the segment's end is the ray's root frame
/// `root`.
inline void plane_crossing(const KdTree& tree, const Ray& ray, const Frame& root,
                           float eps, std::uint32_t plane, bool entry, float& t,
                           Vec3& p) {
    if (!is_kd_plane(plane)) {
        t = entry ? root.ta : root.tb;
        p = entry ? root.a : root.b;
        return;
    }
    const KdNode& nd = tree.node(plane);
    const int k = nd.axis();
    const SlabInterval slab = plane_slab(ray, k, nd.split(), eps);
    t = entry ? slab.lo : slab.hi;
    p = point_on_plane(ray, t, k, nd.split());
}

// ---------------------------------------------------------------------------
// Leaf visitors. leaf() tests a leaf's primitives and returns true to stop the
// whole query; stop_before(t) is asked before a stack entry entered at t.

struct ClosestVisitor {
    const Geometry& geometry;
    const Ray& ray;
    const KdTree& tree;
    float margin;
    float best_t;
    std::uint32_t best_prim = kNoPrimitive;
    TraversalCounters& c;

    ClosestVisitor(const KdTree& t, const Ray& r, float m, TraversalCounters& counters)
        : geometry(t.geometry()),
          ray(r),
          tree(t),
          margin(m),
          best_t(r.tmax),
          c(counters) {}

    bool stop_before(float t_entry) const {
        return best_prim != kNoPrimitive && best_t < t_entry - margin;
    }
    bool leaf(std::uint32_t leaf) {
        Ray r = ray;
        for (std::uint32_t prim : tree.leaf_prims(leaf)) {
            ++c.intersections;
            r.tmax = best_t;
            float t;
            if (geometry.intersect(prim, r, t) &&
                (t < best_t || (t == best_t && prim < best_prim))) {
                best_t = t;
                best_prim = prim;
            }
        }
        return false;
    }
    Hit hit() const { return best_prim == kNoPrimitive ? Hit{} : Hit{best_t, best_prim}; }
};

struct AnyVisitor {
    const Geometry& geometry;
    const Ray& ray;
    const KdTree& tree;
    const IgnorePrims& ignore;
    TraversalCounters& c;
    bool found = false;

    bool stop_before(float) const { return false; }
    bool leaf(std::uint32_t leaf) {
        for (std::uint32_t prim : tree.leaf_prims(leaf)) {
            if (ignore.contains(prim)) continue;
            ++c.intersections;
            float t;
            if (geometry.intersect(prim, ray, t)) {
                found = true;
                return true;
            }
        }
        return false;
    }
};

/// Visits every leaf, tests nothing (boundary rays of shafts).
struct FullSegmentVisitor {
    bool stop_before(float) const { return false; }
    bool leaf(std::uint32_t) { return false; }
};

// ---------------------------------------------------------------------------
// Recorders

struct NullRecorder {
    std::uint32_t root(std::uint32_t, std::uint32_t) { return kNoRecord; }
    std::uint32_t child(std::uint32_t, int, std::uint32_t, std::uint32_t) {
        return kNoRecord;
    }
    void decide(std::uint32_t, TraversalDecision) {}
    void leaf(std::uint32_t) {}
};

struct TreeRecorder {
    TraversalTree& out;
    std::uint32_t root(std::uint32_t kd_node, std::uint32_t exit_plane) {
        const auto id = static_cast<std::uint32_t>(out.nodes.size());
        out.nodes.push_back({kd_node, exit_plane});
        out.roots.push_back(id);
        return id;
    }
    std::uint32_t child(std::uint32_t parent, int which, std::uint32_t kd_node,
                        std::uint32_t exit_plane) {
        const auto id = static_cast<std::uint32_t>(out.nodes.size());
        out.nodes.push_back({kd_node, exit_plane});
        (which == 0 ? out.nodes[parent].first : out.nodes[parent].second) = id;
        return id;
    }
    void decide(std::uint32_t rec, TraversalDecision d) { out.nodes[rec].decision = d; }
    void leaf(std::uint32_t kd_leaf) { out.leaves.push_back(kd_leaf); }
};

// ---------------------------------------------------------------------------
// TA_B^rec (Havran 1998; REFERENCES §3) over a stack of frames.
//
// Per interior node with split s on axis k, entry point a and exit point b:
// both points strictly on one side → that child only (LEFT / RIGHT); on
// different sides → both, near first (the side the ray comes from), the far
// child pushed with its entry point on the plane (the split coordinate forced
// to s). When a or b lies on the plane (within eps) we also visit both
// children — Havran goes to one child only there, but with the Wald–Havran
// classification a primitive touching the plane from one side is stored on
// that side only, so a ray starting, ending or running in the plane must see
// both. Each child gets the part of the segment on its side plus the part
// within eps of the plane (plane_slab): the near child up to where the ray
// leaves that slab, the far child from where it enters it, so a ray running
// within rounding of the plane (dir[k] tiny or 0) gives both children the
// whole stretch it spends there.
/// One step of TA_B^rec (traverse_stack) at interior node `n` for the frame
/// `f` of `ray` in n's cell, with tolerance `eps`. One child (Left, Right): f
/// becomes that child's frame. Both children (LeftRight, RightLeft): `far`
/// gets the far child's frame and f the near child's, which leaves the cell
/// through n's split plane (unless the ray runs parallel to it). Sets the
/// frames' nodes; leaves their records alone.
inline TraversalDecision step_into_children(const KdTree& tree, const Ray& ray, float eps,
                                            std::uint32_t n, Frame& f, Frame& far) {
    const KdNode& node = tree.node(n);
    const int k = node.axis();
    const float s = node.split();
    const float da = f.a[k] - s, db = f.b[k] - s;
    const bool a_on = std::fabs(da) <= eps, b_on = std::fabs(db) <= eps;
    const std::uint32_t left = n + 1, right = node.right_child();
    if (!a_on && !b_on && ((da < 0.0f) == (db < 0.0f))) {
        const bool go_left = da < 0.0f;
        f.node = go_left ? left : right;
        return go_left ? TraversalDecision::Left : TraversalDecision::Right;
    }
    // Both children: the near one (the side the ray comes from) first
    const bool near_left = ray.dir[k] >= 0.0f;
    far = f;
    far.node = near_left ? right : left;
    f.node = near_left ? left : right;
    if (ray.dir[k] != 0.0f) {
        // Far entry and near exit: the slab's ends, clamped into the cell's
        // interval
        const SlabInterval slab = plane_slab(ray, k, s, eps);
        far.ta = std::min(std::max(slab.lo, f.ta), f.tb);
        far.a = point_on_plane(ray, far.ta, k, s);
        f.tb = std::min(std::max(slab.hi, f.ta), f.tb);
        f.b = point_on_plane(ray, f.tb, k, s);
        f.exit_plane = n;
    }
    return near_left ? TraversalDecision::LeftRight : TraversalDecision::RightLeft;
}

template <class Visitor, class Recorder>
void traverse_stack(const KdTree& tree, const Ray& ray, const Tolerance& tol,
                    std::vector<Frame>& stack, Visitor& vis, Recorder& rec,
                    TraversalCounters& c) {
    const float eps = tol.eps;
    while (!stack.empty()) {
        Frame f = stack.back();
        stack.pop_back();
        // Skip (not stop): a ray in a split plane pushes a frame with the same
        // entry as the one it descends into, so deeper frames may start earlier.
        if (vis.stop_before(f.ta)) continue;
        std::uint32_t n = f.node;
        for (;;) {
            const KdNode& node = tree.node(n);
            ++c.steps;
            if (node.is_leaf()) {
                ++c.leaves;
                if (node.leaf_count() == 0) ++c.empty_leaves;
                rec.decide(f.rec, TraversalDecision::Termination);
                rec.leaf(n);
                if (vis.leaf(n)) return;
                break;
            }
            ++c.interior_steps;
            const std::uint32_t parent_rec = f.rec, parent_exit = f.exit_plane;
            Frame g;
            const TraversalDecision d = step_into_children(tree, ray, eps, n, f, g);
            rec.decide(parent_rec, d);
            if (d == TraversalDecision::LeftRight || d == TraversalDecision::RightLeft) {
                g.rec = rec.child(parent_rec, 1, g.node, parent_exit);
                stack.push_back(g);
            }
            n = f.node;
            f.rec = rec.child(parent_rec, 0, n, f.exit_plane);
        }
    }
}

/// TA_B^rec from the root.
template <class Visitor, class Recorder>
void traverse_root(const KdTree& tree, const Ray& ray, Visitor& vis, Recorder& rec,
                   TraversalCounters& c) {
    const Tolerance tol = make_tolerance(tree, ray);
    Frame f;
    int entry_face;
    if (!root_frame(tree, ray, tol.eps, f, entry_face)) return;
    f.rec = rec.root(f.node, f.exit_plane);
    thread_local std::vector<Frame> stack;
    stack.clear();
    stack.push_back(f);
    traverse_stack(tree, ray, tol, stack, vis, rec, c);
}

/// TA_B^rec over the sub-segment [t0, t1] from the root (used by the rope
/// traversal for cells where the ray touches several leaves at once).
template <class Visitor>
void traverse_subsegment(const KdTree& tree, const Ray& ray, float t0, float t1,
                         const Tolerance& tol, Visitor& vis, TraversalCounters& c) {
    Ray sub = ray;
    sub.tmin = t0;
    sub.tmax = std::max(t0, t1);
    Frame f;
    int entry_face;
    if (!root_frame(tree, sub, tol.eps, f, entry_face)) return;
    NullRecorder rec;
    std::vector<Frame> stack;
    stack.push_back(f);
    traverse_stack(tree, ray, tol, stack, vis, rec, c);
}

/// TA_B^rec with the stack filled from a cut.
template <class Visitor, class Recorder>
void traverse_cut(const KdTree& tree, const Ray& ray, std::span<const CutEntry> entries,
                  Visitor& vis, Recorder& rec, TraversalCounters& c) {
    const Tolerance tol = make_tolerance(tree, ray);
    auto snap = [&](Vec3& p, std::uint32_t plane) {
        if (plane == kExitSegmentEnd) return;
        if (plane >= kExitRootFace) {
            const int f = static_cast<int>(plane - kExitRootFace);
            p[f / 2] = (f & 1) ? tree.bounds().hi[f / 2] : tree.bounds().lo[f / 2];
        } else {
            p[tree.node(plane).axis()] = tree.node(plane).split();
        }
    };
    std::vector<Frame> stack(entries.size());
    std::vector<std::uint32_t> recs(entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i)
        recs[i] = rec.root(entries[i].node, entries[i].exit_plane);
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const CutEntry& e = entries[i];
        Frame& f = stack[entries.size() - 1 - i];  // first entry on top
        f.node = e.node;
        f.ta = e.t_entry;
        f.tb = e.t_exit;
        f.a = point_at(ray, e.t_entry);
        f.b = point_at(ray, e.t_exit);
        snap(f.a, e.entry_plane);
        snap(f.b, e.exit_plane);
        f.exit_plane = e.exit_plane;
        f.rec = recs[i];
    }
    traverse_stack(tree, ray, tol, stack, vis, rec, c);
}

// ---------------------------------------------------------------------------
// Rope traversal (Havran, Bittner, Žára 1998): locate the entry leaf, test it,
// leave through the exit face and follow its rope down to the next leaf.
//
// Exactness: a leaf is "clean" when the ray's entry point is near (within eps)
// no face of the cell but its entry face, its exit point near none but its exit
// face, and the descent to it never met a point within eps of a split plane.
// Then the leaves the ray touches inside that cell are just the cell itself and
// the leaves behind its entry and exit faces. Otherwise (the ray passes through
// an edge or corner, starts on a face, or runs inside a face) the ray's part in
// this cell, [t_entry, t_exit], is traversed by TA_B^rec instead, which visits
// every leaf touching it.

/// Descends from `node` to the leaf containing p; ties (p on a plane) by the
/// direction. Sets `ambiguous` when p is within eps of a plane on the way.
inline std::uint32_t descend(const KdTree& tree, std::uint32_t node, const Vec3& p,
                             const Vec3& dir, float eps, bool& ambiguous,
                             TraversalCounters& c) {
    while (!tree.node(node).is_leaf()) {
        const KdNode& nd = tree.node(node);
        ++c.steps;
        ++c.interior_steps;
        const int k = nd.axis();
        const float d = p[k] - nd.split();
        if (std::fabs(d) <= eps) ambiguous = true;
        const bool right = d > 0.0f || (d == 0.0f && dir[k] > 0.0f);
        node = right ? nd.right_child() : node + 1;
    }
    return node;
}

template <class Visitor>
void traverse_ropes(const KdTree& tree, const Ray& ray, std::uint32_t leaf, float te,
                    float t_end, Vec3 pe, int entry_face, bool ambiguous,
                    const Tolerance& tol, Visitor& vis, TraversalCounters& c) {
    const float eps = tol.eps;
    for (;;) {
        const Aabb& cell = tree.leaf_cell(leaf);
        // Exit face and exit point
        float tx = t_end;
        int exit_face = -1;
        for (int k = 0; k < 3; ++k) {
            if (ray.dir[k] == 0.0f) continue;
            const bool pos = ray.dir[k] > 0.0f;
            const float t = ((pos ? cell.hi[k] : cell.lo[k]) - ray.org[k]) / ray.dir[k];
            if (t < tx) {
                tx = t;
                exit_face = 2 * k + (pos ? 1 : 0);
            }
        }
        tx = std::max(tx, te);
        Vec3 px = point_at(ray, tx);
        if (exit_face >= 0)
            px[exit_face / 2] =
                (exit_face & 1) ? cell.hi[exit_face / 2] : cell.lo[exit_face / 2];
        // Clean cell?
        bool degenerate = ambiguous;
        for (int f = 0; f < 6 && !degenerate; ++f) {
            if (tree.rope(leaf, f) == KdTree::kNoRope) continue;
            const int k = f / 2;
            const float plane = (f & 1) ? cell.hi[k] : cell.lo[k];
            const bool near_e = std::fabs(pe[k] - plane) <= eps;
            const bool near_x = std::fabs(px[k] - plane) <= eps;
            if ((near_e && f != entry_face) || (near_x && f != exit_face))
                degenerate = true;
        }
        if (degenerate) {
            traverse_subsegment(tree, ray, te, tx, tol, vis, c);
            if constexpr (requires { vis.found; }) {
                if (vis.found) return;
            }
        } else {
            ++c.steps;
            ++c.leaves;
            if (tree.node(leaf).leaf_count() == 0) ++c.empty_leaves;
            if (vis.leaf(leaf)) return;
        }
        if (exit_face < 0 || vis.stop_before(tx)) return;
        const std::uint32_t next = tree.rope(leaf, exit_face);
        if (next == KdTree::kNoRope) return;
        ambiguous = false;
        leaf = descend(tree, next, px, ray.dir, eps, ambiguous, c);
        te = tx;
        pe = px;
        entry_face = exit_face ^ 1;
    }
}

/// Rope traversal from the root: locate the entry leaf, then follow ropes.
template <class Visitor>
void traverse_ropes_root(const KdTree& tree, const Ray& ray, Visitor& vis,
                         TraversalCounters& c) {
    const Tolerance tol = make_tolerance(tree, ray);
    Frame f;
    int entry_face;
    if (!root_frame(tree, ray, tol.eps, f, entry_face)) return;
    bool ambiguous = false;
    const std::uint32_t leaf =
        descend(tree, KdTree::root(), f.a, ray.dir, tol.eps, ambiguous, c);
    traverse_ropes(tree, ray, leaf, f.ta, f.tb, f.a, entry_face, ambiguous, tol, vis, c);
}

}  // namespace lcts::detail
