#include "lcts/traverse/traversal_tree.h"

#include "lcts/traverse/kd_traversal.h"

namespace lcts {

void record_traversal(const KdTree& tree, const Ray& ray, RecordMode mode,
                      TraversalTree& out, TraversalCounters& counters) {
    out.clear();
    TraversalCounters c;
    c.rays = 1;
    detail::TreeRecorder rec{out};
    if (mode == RecordMode::FullSegment) {
        detail::FullSegmentVisitor vis;
        detail::traverse_root(tree, ray, vis, rec, c);
    } else {
        detail::ClosestVisitor vis(tree, ray, detail::make_tolerance(tree, ray).margin,
                                   c);
        detail::traverse_root(tree, ray, vis, rec, c);
        out.hit = vis.hit();
    }
    counters += c;
}

float exit_plane_t(const KdTree& tree, const Ray& ray, std::uint32_t exit_plane) {
    if (exit_plane == kExitSegmentEnd) return ray.tmax;
    int axis;
    float value;
    if (exit_plane >= kExitRootFace) {
        const int f = static_cast<int>(exit_plane - kExitRootFace);
        axis = f / 2;
        value = (f & 1) ? tree.bounds().hi[axis] : tree.bounds().lo[axis];
    } else {
        axis = tree.node(exit_plane).axis();
        value = tree.node(exit_plane).split();
    }
    return (value - ray.org[axis]) / ray.dir[axis];
}

Hit closest_hit_from_cut(const KdTree& tree, const Ray& ray,
                         std::span<const CutEntry> entries, TraversalCounters& counters) {
    TraversalCounters c;
    c.rays = 1;
    detail::ClosestVisitor vis(tree, ray, detail::make_tolerance(tree, ray).margin, c);
    detail::NullRecorder rec;
    detail::traverse_cut(tree, ray, entries, vis, rec, c);
    counters += c;
    return vis.hit();
}

bool any_hit_from_cut(const KdTree& tree, const Ray& ray,
                      std::span<const CutEntry> entries, TraversalCounters& counters,
                      const IgnorePrims& ignore) {
    TraversalCounters c;
    c.rays = 1;
    detail::AnyVisitor vis{tree.geometry(), ray, tree, ignore, c};
    detail::NullRecorder rec;
    detail::traverse_cut(tree, ray, entries, vis, rec, c);
    counters += c;
    return vis.found;
}

void record_from_cut(const KdTree& tree, const Ray& ray,
                     std::span<const CutEntry> entries, RecordMode mode,
                     TraversalTree& out, TraversalCounters& counters) {
    out.clear();
    TraversalCounters c;
    c.rays = 1;
    detail::TreeRecorder rec{out};
    if (mode == RecordMode::FullSegment) {
        detail::FullSegmentVisitor vis;
        detail::traverse_cut(tree, ray, entries, vis, rec, c);
    } else {
        detail::ClosestVisitor vis(tree, ray, detail::make_tolerance(tree, ray).margin,
                                   c);
        detail::traverse_cut(tree, ray, entries, vis, rec, c);
        out.hit = vis.hit();
    }
    counters += c;
}

namespace {

// Where rope traversal from inside the tree stops: where the ray leaves the
// root box, or the segment's end when it ends inside (or misses the box).
float rope_end(const KdTree& tree, const Ray& ray, float eps) {
    detail::Frame f;
    int face;
    return detail::root_frame(tree, ray, eps, f, face) ? f.tb : ray.tmax;
}

}  // namespace

Hit closest_hit_rope_from(const KdTree& tree, const Ray& ray, std::uint32_t leaf,
                          float t_entry, int entry_face, Hit best,
                          TraversalCounters& counters) {
    TraversalCounters c;
    const detail::Tolerance tol = detail::make_tolerance(tree, ray);
    detail::ClosestVisitor vis(tree, ray, tol.margin, c);
    if (best.valid()) {
        vis.best_t = best.t;
        vis.best_prim = best.prim;
    }
    detail::traverse_ropes(tree, ray, leaf, t_entry, rope_end(tree, ray, tol.eps),
                           detail::point_at(ray, t_entry), entry_face, false, tol, vis,
                           c);
    counters += c;
    return vis.hit();
}

bool any_hit_rope_from(const KdTree& tree, const Ray& ray, std::uint32_t leaf,
                       float t_entry, int entry_face, TraversalCounters& counters,
                       const IgnorePrims& ignore) {
    TraversalCounters c;
    const detail::Tolerance tol = detail::make_tolerance(tree, ray);
    detail::AnyVisitor vis{tree.geometry(), ray, tree, ignore, c};
    detail::traverse_ropes(tree, ray, leaf, t_entry, rope_end(tree, ray, tol.eps),
                           detail::point_at(ray, t_entry), entry_face, false, tol, vis,
                           c);
    counters += c;
    return vis.found;
}

}  // namespace lcts
