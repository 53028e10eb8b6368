#include "lcts/lcts/lcts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "lcts/geometry/polygon.h"
#include "lcts/traverse/kd_traversal.h"

namespace lcts {

namespace {

// Relative floating-point margin on top of the traversal tolerance: the hull of
// the boundary rays' coordinates, widened by this much, contains the computed
// coordinate of every ray of the shaft (float error is a few ulps, 2^-23).
constexpr float kRelMargin = 1e-5f;
// The tighter margin for segment end points (8 ulps of the scale): a sample
// point is computed in double and rounded once, and a segment's end is its
// origin plus its direction, so each lies within two ulps of the hull of the
// boundary segments' end points.
constexpr float kEndMargin = 0x1p-20f;

// Per boundary ray: the root frame and the tolerance of the traversal engine.
struct RayInfo {
    Ray ray;
    detail::Frame root;
    int entry_face = -1;
    bool in_box = false;
    float eps = 0.0f;
};

// The coordinates a plane gives to every ray of the shaft along one axis.
struct Range {
    bool ok = false;
    bool exact = false;  // every ray's coordinate is `lo` bit for bit
    float lo = 0.0f, hi = 0.0f;
    float err = 0.0f;  // absolute floating-point allowance
};

// A thread's buffers for the builder (one build at a time per thread): the
// boundary rays' information and the lockstep frames, reused from build to
// build so that a build allocates nothing once warm but its result.
struct BuilderBuffers {
    std::vector<RayInfo> info;
    std::vector<detail::Frame> frames;
};

BuilderBuffers& builder_buffers() {
    thread_local BuilderBuffers b;
    return b;
}

}  // namespace

// ---------------------------------------------------------------------------
// Lcts accessors

Lcts Lcts::root_cut() {
    Lcts l;
    LctsEntry e;
    e.node = e.last = KdTree::root();
    e.entry_plane = e.last_entry_plane = kExitSegmentEnd;
    e.exit_plane = kExitSegmentEnd;
    e.leaf = false;
    l.m_entries.push_back(e);
    return l;
}

bool Lcts::known_empty() const {
    if (m_entries.empty()) return false;
    return std::all_of(m_entries.begin(), m_entries.end(),
                       [](const LctsEntry& e) { return e.leaf && e.empty; });
}

std::size_t Lcts::leaf_entries() const {
    return static_cast<std::size_t>(std::count_if(
        m_entries.begin(), m_entries.end(), [](const LctsEntry& e) { return e.leaf; }));
}

// ---------------------------------------------------------------------------
// Construction (§4.2.2, §4.2.3, §4.3)

class LctsBuilder {
  public:
    // With `histories` empty the cut is built in lockstep (build_segments).
    LctsBuilder(const KdTree& tree, std::span<const Ray> rays,
                std::span<const HistoryRef> histories, const Lcts* parent,
                const LctsFlags& flags, TraversalCounters* lockstep_counters = nullptr)
        : m_tree(tree),
          m_flags(flags),
          m_parent(parent),
          m_n(static_cast<int>(rays.size())),
          m_lockstep(lockstep_counters) {
        if (rays.empty() || rays.size() > kMaxBoundaryRays)
            throw std::invalid_argument("Lcts::build: need 1 to " +
                                        std::to_string(kMaxBoundaryRays) +
                                        " boundary rays");
        if (!m_lockstep && histories.size() != rays.size())
            throw std::invalid_argument("Lcts::build: one history per boundary ray");
        m_info.resize(rays.size());
        for (std::size_t j = 0; j < rays.size(); ++j) {
            RayInfo& ri = m_info[j];
            ri.ray = rays[j];
            ri.in_box = detail::root_frame(tree, ri.ray, ri.root, ri.entry_face);
            ri.eps = detail::make_tolerance(tree, ri.ray).eps;
        }
        if (!m_lockstep) {
            m_hist.resize(rays.size());
            m_slot.resize(rays.size());
            for (std::size_t j = 0; j < rays.size(); ++j) {
                if (!histories[j].history)
                    throw std::invalid_argument("Lcts::build: null history");
                m_hist[j] = histories[j].history;
                m_slot[j] = histories[j].parent_slot;
                if (m_slot[j] >= 0 && (!parent || m_slot[j] >= parent->arity()))
                    throw std::invalid_argument(
                        "Lcts::build: parent slot without parent");
            }
        }
        analyse_shaft();
        m_out.m_n = m_lockstep ? 0 : m_n;
        m_out.m_histories.assign(m_hist.begin(), m_hist.end());
    }

    Lcts build() {
        if (m_lockstep) return build_lockstep();
        std::array<std::uint32_t, kMaxBoundaryRays> ptr{};
        if (!m_parent) {
            for (int j = 0; j < m_n; ++j)
                ptr[j] = m_hist[j]->roots.empty() ? kNoRecord : m_hist[j]->roots[0];
            dfs(KdTree::root(), root_entry_plane(), root_exit_plane(), ptr.data(),
                m_root_ok);
        } else {
            const std::size_t copy =
                m_flags.initial_leaf_sequence ? m_parent->initial_leaves() : 0;
            for (std::size_t i = 0; i < m_parent->size(); ++i) {
                const LctsEntry& pe = m_parent->entries()[i];
                for (int j = 0; j < m_n; ++j) {
                    if (m_slot[j] >= 0) {
                        ptr[j] = m_parent->pointer(i, m_slot[j]);
                    } else {
                        const auto& roots = m_hist[j]->roots;
                        ptr[j] = i < roots.size() ? roots[i] : kNoRecord;
                    }
                }
                if (i < copy) {
                    // §4.3.3: the parent's initial leaves are this shaft's too
                    emit_entry(pe, ptr.data());
                } else {
                    dfs_from_parent(pe, ptr.data());
                }
            }
        }
        finish();
        return std::move(m_out);
    }

  private:
    const KdTree& m_tree;
    LctsFlags m_flags;
    const Lcts* m_parent;
    int m_n;
    std::vector<const TraversalTree*> m_hist;
    std::vector<int> m_slot;
    std::vector<RayInfo>& m_info = builder_buffers().info;
    Lcts m_out;
    bool m_frustum = false;  // common origin, unit directions
    float m_cos = 0.0f;      // lower bound of |Σ λ_i d_i| over the frustum
    Vec3 m_dlo, m_dhi;       // direction range per axis (unit directions of the cone)
    bool m_root_ok = false;
    float m_eps_min = 0.0f, m_eps_max = 0.0f;
    // Lockstep construction: the counters it adds its steps to, and the frames
    // of the boundary segments, m_n per node on the current path.
    TraversalCounters* m_lockstep = nullptr;
    std::vector<detail::Frame>& m_frames = builder_buffers().frames;

    // The planes of the root entry: the rays' common root face or segment end
    // where the root conditions hold, else the segment's ends.
    std::uint32_t root_entry_plane() const {
        const int f = m_info[0].entry_face;
        if (!m_root_ok || f < 0) return kExitSegmentEnd;
        return kExitRootFace + static_cast<std::uint32_t>(f);
    }
    std::uint32_t root_exit_plane() const {
        return m_root_ok ? m_info[0].root.exit_plane : kExitSegmentEnd;
    }

    const TraversalTreeNode* rec(int j, std::uint32_t p) const {
        return p == kNoRecord ? nullptr : &m_hist[j]->nodes[p];
    }

    // Shaft shape and the root-level conditions: every ray enters and leaves the
    // root box the same way, robustly, so every ray of the shaft does too.
    void analyse_shaft() {
        m_eps_min = kInfinity;
        m_eps_max = 0.0f;
        bool all_in = true;
        m_frustum = true;
        for (const RayInfo& ri : m_info) {
            all_in = all_in && ri.in_box;
            m_eps_min = std::min(m_eps_min, ri.eps);
            m_eps_max = std::max(m_eps_max, ri.eps);
            if (!m_frustum) continue;
            if (!(ri.ray.org.array() == m_info[0].ray.org.array()).all())
                m_frustum = false;
            if (std::fabs(ri.ray.dir.norm() - 1.0f) > 1e-5f) m_frustum = false;
            if (ri.ray.tmin != m_info[0].ray.tmin || ri.ray.tmax != m_info[0].ray.tmax)
                m_frustum = false;
        }
        if (m_frustum) {
            Vec3 m = Vec3::Zero();
            for (const RayInfo& ri : m_info) m += ri.ray.dir;
            if (m.norm() <= 0.0f) {
                m_frustum = false;
            } else {
                m.normalize();
                m_cos = 1.0f;
                m_dlo = Vec3::Constant(kInfinity);
                m_dhi = Vec3::Constant(-kInfinity);
                for (const RayInfo& ri : m_info) {
                    m_cos = std::min(m_cos, ri.ray.dir.dot(m));
                    m_dlo = m_dlo.cwiseMin(ri.ray.dir);
                    m_dhi = m_dhi.cwiseMax(ri.ray.dir);
                }
                if (m_cos < 0.2f) m_frustum = false;
            }
        }
        m_root_ok = all_in && root_robust();
    }

    bool root_robust() const {
        const Aabb& box = m_tree.bounds();
        for (const RayInfo& ri : m_info) {
            if (ri.entry_face != m_info[0].entry_face) return false;
            if (ri.root.exit_plane != m_info[0].root.exit_plane) return false;
        }
        // Entry: through one face (hull inside the face) or inside the box
        const int ef = m_info[0].entry_face;
        for (int k = 0; k < 3; ++k) {
            if (ef >= 0 && k == ef / 2) continue;
            if (ef < 0 && !m_frustum) {
                if (!end_inside_grown_box(true, k)) return false;
                continue;
            }
            const Range r = point_range(true, k);
            if (!r.ok) return false;
            const float band = r.err + m_eps_max;
            if (!(r.lo > box.lo[k] + band && r.hi < box.hi[k] - band)) return false;
        }
        if (ef >= 0 && m_frustum) {
            // Every ray of the frustum meets the face plane beyond tmin
            const int k = ef / 2;
            const float face = (ef & 1) ? box.hi[k] : box.lo[k];
            const float dist = std::fabs(face - m_info[0].ray.org[k]);
            if (!(dist > m_info[0].ray.tmin * (1.0f + 1e-4f) + m_eps_max)) return false;
        }
        // Exit: through one face (hull inside the face) or at the segment end
        const std::uint32_t xp = m_info[0].root.exit_plane;
        const int xf = xp == kExitSegmentEnd ? -1 : static_cast<int>(xp - kExitRootFace);
        for (int k = 0; k < 3; ++k) {
            if (xf >= 0 && k == xf / 2) continue;
            if (xf < 0 && !m_frustum) {
                if (!end_inside_grown_box(false, k)) return false;
                continue;
            }
            const Range r = point_range(false, k);
            if (!r.ok) return false;
            const float band = r.err + m_eps_max;
            if (!(r.lo > box.lo[k] + band && r.hi < box.hi[k] - band)) return false;
        }
        if (xf >= 0) {
            // tmax beyond the face for every ray of the shaft
            for (const RayInfo& ri : m_info)
                if (!(ri.root.tb < ri.ray.tmax * (1.0f - 1e-4f))) return false;
        }
        return true;
    }

    // True when coordinate k of the start (`start`) or end point of every
    // segment of the shaft lies inside the root box grown by the traversal
    // tolerance, with the floating-point margin to spare. Such segments start
    // (end) inside the box that root_frame clips against, so their root frame
    // begins (ends) at the segment's own end, as the boundary segments' do,
    // even for points on the box's faces (walls of a room).
    bool end_inside_grown_box(bool start, int k) const {
        const Aabb& box = m_tree.bounds();
        float lo = kInfinity, hi = -kInfinity, scale = 0.0f;
        for (const RayInfo& ri : m_info) {
            const float t = start ? ri.ray.tmin : ri.ray.tmax;
            const float v = detail::point_at(ri.ray, t)[k];
            if (!std::isfinite(v)) return false;
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            scale = std::max({scale, std::fabs(v), std::fabs(ri.ray.org[k])});
        }
        scale = std::max({scale, std::fabs(box.lo[k]), std::fabs(box.hi[k])});
        const float err = kEndMargin * scale;
        return lo - err > box.lo[k] - m_eps_min && hi + err < box.hi[k] + m_eps_min;
    }

    // Range of the root entry (or exit) point's coordinate k over the shaft.
    Range point_range(bool entry, int k) const {
        Range r;
        r.ok = true;
        r.lo = kInfinity;
        r.hi = -kInfinity;
        float scale = 0.0f;
        for (const RayInfo& ri : m_info) {
            const Vec3& p = entry ? ri.root.a : ri.root.b;
            if (!std::isfinite(p[k])) return Range{};
            r.lo = std::min(r.lo, p[k]);
            r.hi = std::max(r.hi, p[k]);
            scale = std::max({scale, std::fabs(p[k]), std::fabs(ri.ray.org[k])});
        }
        const bool at_end = entry ? m_info[0].entry_face < 0
                                  : m_info[0].root.exit_plane == kExitSegmentEnd;
        if (at_end && m_frustum) {
            // Points org + T·d on a sphere cap: d[k] in [min(lo, lo/c), max(hi, hi/c)]
            const float T = entry ? m_info[0].ray.tmin : m_info[0].ray.tmax;
            if (!std::isfinite(T)) return Range{};
            const float o = m_info[0].ray.org[k];
            const float dlo = std::min(m_dlo[k], m_dlo[k] / m_cos);
            const float dhi = std::max(m_dhi[k], m_dhi[k] / m_cos);
            r.lo = std::min(r.lo, o + T * dlo);
            r.hi = std::max(r.hi, o + T * dhi);
        }
        r.err = kRelMargin * scale;
        return r;
    }

    // Range of coordinate k of the point where every ray of the shaft enters
    // (`entry`) or leaves plane p as the node's entry or exit point.
    Range plane_range(std::uint32_t p, bool entry, int k) const {
        if (is_kd_plane(p)) {
            const KdNode& nd = m_tree.node(p);
            if (nd.axis() == k) {
                Range r;
                r.ok = r.exact = true;
                r.lo = r.hi = nd.split();
                return r;
            }
            const int kp = nd.axis();
            const float s = nd.split();
            Range r;
            r.ok = true;
            r.lo = kInfinity;
            r.hi = -kInfinity;
            float scale = 0.0f, graze = 0.0f;
            for (const RayInfo& ri : m_info) {
                const Ray& ray = ri.ray;
                if (ray.dir[kp] == 0.0f) return Range{};
                const float t = (s - ray.org[kp]) / ray.dir[kp];
                const float v =
                    ray.dir[k] == 0.0f ? ray.org[k] : ray.org[k] + t * ray.dir[k];
                if (!std::isfinite(v)) return Range{};
                r.lo = std::min(r.lo, v);
                r.hi = std::max(r.hi, v);
                graze = std::max(graze,
                                 ray.dir.cwiseAbs().maxCoeff() / std::fabs(ray.dir[kp]));
                scale = std::max({scale, std::fabs(v), std::fabs(ray.org[k]),
                                  std::fabs(v - ray.org[k]) * graze});
            }
            // TA_B^rec enters and leaves the plane where the ray enters and leaves
            // its eps-slab, up to eps·|dir_k / dir_kp| <= eps·graze from v.
            r.err = kRelMargin * scale + m_eps_max * graze;
            return r;
        }
        // Root face or segment end: the root frame's points
        if (!m_root_ok) return Range{};
        return point_range(entry, k);
    }

    // Side of split s for every ray of the shaft: -1, 0 (on the plane within the
    // traversal tolerance), +1; 2 when it differs or cannot be proven.
    int robust_side(const Range& r, float s) const {
        if (!r.ok) return 2;
        if (r.exact) {
            const float d = std::fabs(r.lo - s);
            if (d <= m_eps_min) return 0;
            if (d > m_eps_max) return r.lo < s ? -1 : 1;
            return 2;
        }
        const float band = m_eps_max + r.err + kRelMargin * std::fabs(s);
        if (r.hi < s - band) return -1;
        if (r.lo > s + band) return 1;
        return 2;
    }

    // Descend into node? All rays visited it with the same decision, robustly.
    bool agree(std::uint32_t node, std::uint32_t entry, std::uint32_t exit,
               const std::uint32_t* ptr) const {
        const KdNode& nd = m_tree.node(node);
        if (nd.is_leaf()) return false;
        const TraversalTreeNode* r0 = rec(0, ptr[0]);
        if (!r0 || r0->decision == TraversalDecision::Termination) return false;
        for (int j = 1; j < m_n; ++j) {
            const TraversalTreeNode* r = rec(j, ptr[j]);
            if (!r || r->decision != r0->decision) return false;
        }
        const int k = nd.axis();
        const float s = nd.split();
        if (robust_side(plane_range(entry, true, k), s) == 2) return false;
        if (robust_side(plane_range(exit, false, k), s) == 2) return false;
        return true;
    }

    void dfs(std::uint32_t node, std::uint32_t entry, std::uint32_t exit,
             const std::uint32_t* ptr, bool may_descend) {
        if (!may_descend || !agree(node, entry, exit, ptr)) {
            LctsEntry e;
            e.node = e.last = node;
            e.entry_plane = e.last_entry_plane = entry;
            e.exit_plane = exit;
            e.leaf = m_tree.node(node).is_leaf();
            e.empty = e.leaf && m_tree.node(node).leaf_count() == 0;
            emit_entry(e, ptr);
            return;
        }
        const KdNode& nd = m_tree.node(node);
        const TraversalDecision d = rec(0, ptr[0])->decision;
        std::array<std::uint32_t, kMaxBoundaryRays> first{}, second{};
        for (int j = 0; j < m_n; ++j) {
            first[j] = rec(j, ptr[j])->first;
            second[j] = rec(j, ptr[j])->second;
        }
        const std::uint32_t left = node + 1, right = nd.right_child();
        switch (d) {
            case TraversalDecision::Left:
                dfs(left, entry, exit, first.data(), true);
                break;
            case TraversalDecision::Right:
                dfs(right, entry, exit, first.data(), true);
                break;
            case TraversalDecision::LeftRight:
                dfs(left, entry, node, first.data(), true);
                dfs(right, node, exit, second.data(), true);
                break;
            case TraversalDecision::RightLeft:
                dfs(right, entry, node, first.data(), true);
                dfs(left, node, exit, second.data(), true);
                break;
            case TraversalDecision::Termination:
                break;
        }
    }

    // build_segments: TA_B^rec's decisions of all boundary segments taken
    // together, node by node, from their frames; nothing is recorded.
    Lcts build_lockstep() {
        const bool all_in = std::all_of(m_info.begin(), m_info.end(),
                                        [](const RayInfo& ri) { return ri.in_box; });
        m_frames.resize(static_cast<std::size_t>(m_n));
        if (!m_parent) {
            for (int j = 0; j < m_n; ++j) m_frames[j] = m_info[j].root;
            walk(KdTree::root(), root_entry_plane(), root_exit_plane(), 0, m_root_ok);
        } else {
            const std::size_t copy =
                m_flags.initial_leaf_sequence ? m_parent->initial_leaves() : 0;
            for (std::size_t i = 0; i < m_parent->size(); ++i) {
                const LctsEntry& pe = m_parent->entries()[i];
                if (i < copy || pe.leaf || !all_in) {
                    emit_entry(pe, nullptr);
                    continue;
                }
                // Each segment's frame in the entry's cell, as traversal from
                // the cut starts it
                for (int j = 0; j < m_n; ++j) {
                    const RayInfo& ri = m_info[j];
                    detail::Frame& f = m_frames[j];
                    f.node = pe.node;
                    detail::plane_crossing(m_tree, ri.ray, ri.root, ri.eps,
                                           pe.entry_plane, true, f.ta, f.a);
                    detail::plane_crossing(m_tree, ri.ray, ri.root, ri.eps, pe.exit_plane,
                                           false, f.tb, f.b);
                    f.exit_plane = pe.exit_plane;
                }
                walk(pe.node, pe.entry_plane, pe.exit_plane, 0, true);
            }
        }
        finish();
        return std::move(m_out);
    }

    // dfs in lockstep: the segments' frames in `node`'s cell are
    // m_frames[at, at + m_n).
    void walk(std::uint32_t node, std::uint32_t entry, std::uint32_t exit, std::size_t at,
              bool may_descend) {
        const KdNode& nd = m_tree.node(node);
        std::optional<TraversalDecision> d;
        if (may_descend && !nd.is_leaf()) d = common_decision(node, entry, exit, at);
        if (!d) {
            LctsEntry e;
            e.node = e.last = node;
            e.entry_plane = e.last_entry_plane = entry;
            e.exit_plane = exit;
            e.leaf = nd.is_leaf();
            e.empty = e.leaf && nd.leaf_count() == 0;
            emit_entry(e, nullptr);
            return;
        }
        if (*d == TraversalDecision::Left || *d == TraversalDecision::Right) {
            walk(m_frames[at].node, entry, exit, at, true);
            return;
        }
        const std::size_t far_at = m_frames.size();
        m_frames.resize(far_at + static_cast<std::size_t>(m_n));
        for (int j = 0; j < m_n; ++j)
            detail::step_into_children(m_tree, m_info[j].ray, m_info[j].eps, node,
                                       m_frames[at + j], m_frames[far_at + j]);
        walk(m_frames[at].node, entry, node, at, true);
        walk(m_frames[far_at].node, node, exit, far_at, true);
        m_frames.resize(far_at);
    }

    // The decision every segment takes at interior `node`, robustly (agree),
    // with the one-child frames already moved to the child; nullopt when the
    // segments differ or the decision cannot be proven for the whole shaft.
    std::optional<TraversalDecision> common_decision(std::uint32_t node,
                                                     std::uint32_t entry,
                                                     std::uint32_t exit, std::size_t at) {
        m_lockstep->steps += static_cast<std::uint64_t>(m_n);
        const KdNode& nd = m_tree.node(node);
        const int k = nd.axis();
        const float s = nd.split();
        std::optional<TraversalDecision> d;
        for (int j = 0; j < m_n; ++j) {
            const detail::Frame& f = m_frames[at + j];
            const float da = f.a[k] - s, db = f.b[k] - s, eps = m_info[j].eps;
            const bool one = std::fabs(da) > eps && std::fabs(db) > eps &&
                             ((da < 0.0f) == (db < 0.0f));
            const TraversalDecision dj =
                one ? (da < 0.0f ? TraversalDecision::Left : TraversalDecision::Right)
                    : (m_info[j].ray.dir[k] >= 0.0f ? TraversalDecision::LeftRight
                                                    : TraversalDecision::RightLeft);
            if (d && dj != *d) return std::nullopt;
            d = dj;
        }
        if (robust_side(plane_range(entry, true, k), s) == 2) return std::nullopt;
        if (robust_side(plane_range(exit, false, k), s) == 2) return std::nullopt;
        if (*d == TraversalDecision::Left || *d == TraversalDecision::Right) {
            detail::Frame unused;
            for (int j = 0; j < m_n; ++j)
                detail::step_into_children(m_tree, m_info[j].ray, m_info[j].eps, node,
                                           m_frames[at + j], unused);
        }
        return d;
    }

    void dfs_from_parent(const LctsEntry& pe, const std::uint32_t* ptr) {
        if (pe.leaf) {
            emit_entry(pe, ptr);
            return;
        }
        dfs(pe.node, pe.entry_plane, pe.exit_plane, ptr, true);
    }

    void emit_entry(const LctsEntry& in, const std::uint32_t* ptr) {
        auto& es = m_out.m_entries;
        if (m_flags.unify_empty && in.leaf && in.empty && !es.empty() && es.back().leaf &&
            es.back().empty) {
            // §4.3.1: extend the previous empty entry over this one
            es.back().last = in.last;
            es.back().last_entry_plane = in.last_entry_plane;
            es.back().exit_plane = in.exit_plane;
            return;
        }
        LctsEntry e = in;
        e.ptr = static_cast<std::uint32_t>(m_out.m_ptrs.size());
        if (ptr) m_out.m_ptrs.insert(m_out.m_ptrs.end(), ptr, ptr + m_n);
        es.push_back(e);
    }

    void finish() {
        auto& es = m_out.m_entries;
        std::size_t k = 0;
        while (k < es.size() && es[k].leaf) ++k;
        m_out.m_initial_leaves = k;
        if (m_flags.termination_object && !m_lockstep) find_termination_object();
    }

    // §4.3.2: conditions 1, 2 and 3 (3a/3b with unification).
    void find_termination_object() {
        if (!m_frustum || !m_root_ok) return;
        const auto& es = m_out.m_entries;
        const TraversalTree* h0 = m_hist[0];
        if (!h0->hit.valid() || h0->leaves.empty()) return;
        const std::uint32_t prim = h0->hit.prim;
        const std::uint32_t cell = h0->leaves.back();
        for (const TraversalTree* h : m_hist)
            if (h->hit.prim != prim || h->leaves.empty() || h->leaves.back() != cell)
                return;
        const KdNode& c = m_tree.node(cell);
        if (c.leaf_count() != 1 || m_tree.leaf_prims(cell)[0] != prim) return;
        if (!is_convex_primitive(m_tree.geometry(), prim)) return;
        for (std::size_t i = 0; i < es.size(); ++i) {
            const LctsEntry& e = es[i];
            if (e.leaf && e.node == cell && !e.empty) {
                m_out.m_term_entry = static_cast<std::uint32_t>(i);
                m_out.m_term_prim = prim;
                return;
            }
            if (!(e.leaf && e.empty)) return;  // condition 3
        }
    }
};

Lcts Lcts::build(const KdTree& tree, std::span<const Ray> rays,
                 std::span<const HistoryRef> histories, const Lcts* parent,
                 const LctsFlags& flags) {
    LctsBuilder b(tree, rays, histories, parent, flags);
    return b.build();
}

Lcts Lcts::build_segments(const KdTree& tree, std::span<const Ray> rays,
                          const Lcts* parent, const LctsFlags& flags,
                          TraversalCounters& counters) {
    LctsBuilder b(tree, rays, {}, parent, flags, &counters);
    return b.build();
}

}  // namespace lcts
