#include "lcts/kdtree/kdtree.h"

#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "lcts/kdtree/sah.h"
#include "lcts/scene/error.h"
#include "lcts/util/timer.h"

namespace lcts {

// ---------------------------------------------------------------------------
// KdNode

void KdNode::set_interior(int axis, float split, std::uint32_t right_child) {
    if (axis < 0 || axis > 2) throw std::out_of_range("KdNode: axis must be 0, 1 or 2");
    if (right_child >= (1u << 30))
        throw std::out_of_range("KdNode: right child index does not fit in 30 bits");
    if (!std::isfinite(split)) throw std::out_of_range("KdNode: split must be finite");
    m_split = split;
    m_bits = (right_child << 2) | static_cast<std::uint32_t>(axis);
}

void KdNode::set_leaf(std::uint32_t count, std::uint32_t offset) {
    if (offset >= (1u << 30))
        throw std::out_of_range("KdNode: leaf offset does not fit in 30 bits");
    m_count = count;
    m_bits = (offset << 2) | kLeafFlag;
}

// ---------------------------------------------------------------------------
// Parameters

KdBuildParams KdBuildParams::paper() {
    KdBuildParams p;
    p.max_depth = 16;
    p.leaf_size = 2;
    return p;
}

KdBuildParams KdBuildParams::standard() {
    return KdBuildParams{};
}

KdBuildParams params_for(KdPreset preset) {
    return preset == KdPreset::Paper ? KdBuildParams::paper() : KdBuildParams::standard();
}

namespace {

constexpr int kMaxDepthCap = 60;  // traversal stacks hold 64 entries

const char* type_name(PrimType t) {
    switch (t) {
        case PrimType::Triangle:
            return "triangle";
        case PrimType::Polygon:
            return "polygon";
        case PrimType::Patch:
            return "patch";
        case PrimType::Sphere:
            return "sphere";
        case PrimType::Cone:
            return "cone";
    }
    return "primitive";
}

// True when every number defining the primitive is finite (and radii >= 0).
bool primitive_finite(const Geometry& g, std::uint32_t prim) {
    switch (g.type(prim)) {
        case PrimType::Triangle: {
            const Triangle& t = g.triangle(prim);
            return t.v0.allFinite() && t.e1.allFinite() && t.e2.allFinite() &&
                   (t.v0 + t.e1).allFinite() && (t.v0 + t.e2).allFinite();
        }
        case PrimType::Polygon:
        case PrimType::Patch: {
            const Polygon& p = g.polygon(prim);
            if (!p.normal.allFinite() || !std::isfinite(p.d)) return false;
            for (const Vec3& v : g.polygon_vertices(prim))
                if (!v.allFinite()) return false;
            return true;
        }
        case PrimType::Sphere: {
            const Sphere& s = g.sphere(prim);
            return s.center.allFinite() && std::isfinite(s.radius) && s.radius >= 0.0f;
        }
        case PrimType::Cone: {
            const Cone& c = g.cone(prim);
            return c.base.allFinite() && c.apex.allFinite() &&
                   std::isfinite(c.base_radius) && std::isfinite(c.apex_radius) &&
                   c.base_radius >= 0.0f && c.apex_radius >= 0.0f && c.base != c.apex;
        }
    }
    return false;
}

// Build events of the sweep (Wald & Havran 2006, §4.2). At equal positions the
// order is end < planar < start, which the sweep relies on.
enum EventType : std::uint8_t { kEnd = 0, kPlanar = 1, kStart = 2 };

struct Event {
    float pos;
    std::uint32_t ref;  // local index into the node's reference arrays
    std::uint8_t type;
};

inline bool event_less(const Event& a, const Event& b) {
    if (a.pos != b.pos) return a.pos < b.pos;
    if (a.type != b.type) return a.type < b.type;
    return a.ref < b.ref;
}

void add_events(std::vector<Event>& out, const Aabb& box, int axis, std::uint32_t ref) {
    const float lo = box.lo[axis], hi = box.hi[axis];
    if (lo == hi) {
        out.push_back({lo, ref, kPlanar});
    } else {
        out.push_back({lo, ref, kStart});
        out.push_back({hi, ref, kEnd});
    }
}

// The references of one node under construction: primitive ids, their boxes
// (clipped to the node's cell) and the three sorted event lists.
struct NodeInput {
    Aabb cell;
    std::vector<std::uint32_t> prims;
    std::vector<Aabb> boxes;
    std::array<std::vector<Event>, 3> events;
};

struct Subtree {
    std::vector<KdNode> nodes;
    std::vector<std::uint32_t> prims;
};

struct Split {
    int axis = -1;
    float pos = 0.0f;
    bool planar_left = false;
    double cost = 0.0;        // with λ
    double cost_plain = 0.0;  // without λ (termination test)
};

enum Side : std::uint8_t { kLeft, kRight, kBoth };

class Builder {
  public:
    Builder(const Geometry& g, const KdBuildParams& p, int max_depth)
        : m_geometry(g), m_params(p), m_max_depth(max_depth) {
        m_cost.k_traversal = p.cost_traversal;
        m_cost.k_intersect = p.cost_intersect;
        m_cost.empty_bonus = p.empty_bonus;
    }

    Subtree build(NodeInput& in, int depth) const {
        const auto n = static_cast<std::uint32_t>(in.prims.size());
        // Termination: depth, leaf size, SAH (§4.1: leaf when no split is cheaper
        // than intersecting everything, tested without the empty bonus)
        if (n == 0 || depth >= m_max_depth ||
            (m_params.leaf_size > 0 &&
             n <= static_cast<std::uint32_t>(m_params.leaf_size)))
            return make_leaf(in);
        const Split split = find_split(in);
        if (split.axis < 0 || split.cost_plain > m_cost.leaf(n)) return make_leaf(in);

        NodeInput left, right;
        partition(in, split, left, right);
        Subtree ls, rs;
        if (left.prims.size() + right.prims.size() > 4096) {
            tbb::parallel_invoke([&] { ls = build(left, depth + 1); },
                                 [&] { rs = build(right, depth + 1); });
        } else {
            ls = build(left, depth + 1);
            rs = build(right, depth + 1);
        }
        return join(split, std::move(ls), std::move(rs));
    }

  private:
    Subtree make_leaf(const NodeInput& in) const {
        Subtree s;
        s.nodes.resize(1);
        s.nodes[0].set_leaf(static_cast<std::uint32_t>(in.prims.size()), 0);
        s.prims = in.prims;
        // Sorted ids: deterministic leaf contents and ties resolved in id order.
        std::sort(s.prims.begin(), s.prims.end());
        return s;
    }

    // Node layout: depth-first preorder, the left child right after its parent.
    static Subtree join(const Split& split, Subtree ls, Subtree rs) {
        Subtree out;
        out.nodes.reserve(1 + ls.nodes.size() + rs.nodes.size());
        out.prims.reserve(ls.prims.size() + rs.prims.size());
        const auto left_nodes = static_cast<std::uint32_t>(ls.nodes.size());
        const auto left_prims = static_cast<std::uint32_t>(ls.prims.size());
        out.nodes.emplace_back();
        out.nodes[0].set_interior(split.axis, split.pos, 1 + left_nodes);
        auto append = [&](const Subtree& s, std::uint32_t node_base,
                          std::uint32_t prim_base) {
            for (const KdNode& nd : s.nodes) {
                KdNode copy;
                if (nd.is_leaf())
                    copy.set_leaf(nd.leaf_count(), nd.leaf_offset() + prim_base);
                else
                    copy.set_interior(nd.axis(), nd.split(),
                                      nd.right_child() + node_base);
                out.nodes.push_back(copy);
            }
        };
        append(ls, 1, 0);
        append(rs, 1 + left_nodes, left_prims);
        out.prims.insert(out.prims.end(), ls.prims.begin(), ls.prims.end());
        out.prims.insert(out.prims.end(), rs.prims.begin(), rs.prims.end());
        return out;
    }

    // SAH sweep over the sorted events of every axis (§4.2, Algorithm 4).
    Split find_split(const NodeInput& in) const {
        Split best;
        const double area_v = surface_area(in.cell);
        if (!(area_v > 0.0)) return best;
        const auto n = static_cast<std::uint32_t>(in.prims.size());
        for (int k = 0; k < 3; ++k) {
            const std::vector<Event>& ev = in.events[k];
            std::uint32_t n_l = 0, n_r = n;
            std::size_t i = 0;
            while (i < ev.size()) {
                const float p = ev[i].pos;
                std::uint32_t n_end = 0, n_planar = 0, n_start = 0;
                while (i < ev.size() && ev[i].pos == p && ev[i].type == kEnd)
                    ++n_end, ++i;
                while (i < ev.size() && ev[i].pos == p && ev[i].type == kPlanar)
                    ++n_planar, ++i;
                while (i < ev.size() && ev[i].pos == p && ev[i].type == kStart)
                    ++n_start, ++i;
                n_r -= n_planar + n_end;
                // Only planes strictly inside the cell: no flat children.
                if (p > in.cell.lo[k] && p < in.cell.hi[k]) {
                    Aabb bl = in.cell, br = in.cell;
                    bl.hi[k] = p;
                    br.lo[k] = p;
                    const double al = surface_area(bl), ar = surface_area(br);
                    // Planar primitives in the plane go to the cheaper side.
                    const double c_left =
                        m_cost.split(area_v, al, ar, n_l + n_planar, n_r);
                    const double c_right =
                        m_cost.split(area_v, al, ar, n_l, n_r + n_planar);
                    const bool left = c_left <= c_right;
                    const double c = left ? c_left : c_right;
                    if (best.axis < 0 || c < best.cost) {
                        best.axis = k;
                        best.pos = p;
                        best.planar_left = left;
                        best.cost = c;
                        best.cost_plain =
                            left
                                ? m_cost.split_plain(area_v, al, ar, n_l + n_planar, n_r)
                                : m_cost.split_plain(area_v, al, ar, n_l, n_r + n_planar);
                    }
                }
                n_l += n_start + n_planar;
            }
        }
        return best;
    }

    // Classifies the references and splits the event lists without re-sorting
    // (§4.3): events of one-sided references keep their order; only straddling
    // references are re-clipped to each child and get new events, which are
    // sorted (few) and merged in.
    void partition(NodeInput& in, const Split& split, NodeInput& left,
                   NodeInput& right) const {
        const int k = split.axis;
        const float s = split.pos;
        const std::size_t n = in.prims.size();
        left.cell = right.cell = in.cell;
        left.cell.hi[k] = s;
        right.cell.lo[k] = s;

        std::vector<std::uint8_t> side(n);
        std::vector<std::uint32_t> local(n);  // id in its child (side kLeft or kRight)
        std::vector<std::uint32_t> both;
        for (std::size_t i = 0; i < n; ++i) {
            const float lo = in.boxes[i].lo[k], hi = in.boxes[i].hi[k];
            if (lo == s && hi == s)
                side[i] = split.planar_left ? kLeft : kRight;
            else if (hi <= s)
                side[i] = kLeft;
            else if (lo >= s)
                side[i] = kRight;
            else
                side[i] = kBoth;
            if (side[i] == kLeft) {
                local[i] = static_cast<std::uint32_t>(left.prims.size());
                left.prims.push_back(in.prims[i]);
                left.boxes.push_back(in.boxes[i]);
            } else if (side[i] == kRight) {
                local[i] = static_cast<std::uint32_t>(right.prims.size());
                right.prims.push_back(in.prims[i]);
                right.boxes.push_back(in.boxes[i]);
            } else {
                both.push_back(static_cast<std::uint32_t>(i));
            }
        }
        // Straddling references: clip to each child (perfect splits).
        std::vector<std::uint32_t> new_left, new_right;  // local ids in the children
        for (std::uint32_t i : both) {
            const std::uint32_t prim = in.prims[i];
            for (int c = 0; c < 2; ++c) {
                NodeInput& child = c == 0 ? left : right;
                Aabb box = m_params.perfect_splits
                               ? m_geometry.clipped_bounds(prim, child.cell)
                                     .intersection(in.boxes[i])
                               : in.boxes[i].intersection(child.cell);
                if (box.empty()) continue;
                (c == 0 ? new_left : new_right)
                    .push_back(static_cast<std::uint32_t>(child.prims.size()));
                child.prims.push_back(prim);
                child.boxes.push_back(box);
            }
        }
        for (int j = 0; j < 3; ++j) {
            std::vector<Event> l_old, r_old, l_new, r_new;
            l_old.reserve(in.events[j].size());
            r_old.reserve(in.events[j].size());
            for (const Event& e : in.events[j]) {
                if (side[e.ref] == kLeft)
                    l_old.push_back({e.pos, local[e.ref], e.type});
                else if (side[e.ref] == kRight)
                    r_old.push_back({e.pos, local[e.ref], e.type});
            }
            for (std::uint32_t r : new_left) add_events(l_new, left.boxes[r], j, r);
            for (std::uint32_t r : new_right) add_events(r_new, right.boxes[r], j, r);
            std::sort(l_new.begin(), l_new.end(), event_less);
            std::sort(r_new.begin(), r_new.end(), event_less);
            left.events[j].resize(l_old.size() + l_new.size());
            right.events[j].resize(r_old.size() + r_new.size());
            std::merge(l_old.begin(), l_old.end(), l_new.begin(), l_new.end(),
                       left.events[j].begin(), event_less);
            std::merge(r_old.begin(), r_old.end(), r_new.begin(), r_new.end(),
                       right.events[j].begin(), event_less);
            std::vector<Event>().swap(in.events[j]);
        }
        std::vector<std::uint32_t>().swap(in.prims);
        std::vector<Aabb>().swap(in.boxes);
    }

    const Geometry& m_geometry;
    KdBuildParams m_params;
    SahCost m_cost;
    int m_max_depth;
};

}  // namespace

// ---------------------------------------------------------------------------
// KdTree

KdTree::KdTree(const Geometry& geometry, const KdBuildParams& params)
    : m_geometry(&geometry) {
    const Stopwatch clock;
    const std::uint32_t n = geometry.size();

    // Validate the input and compute the primitives' boxes
    NodeInput root;
    root.prims.resize(n);
    root.boxes.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!primitive_finite(geometry, i))
            throw InputError("", 0,
                             "primitive " + std::to_string(i) + " (" +
                                 type_name(geometry.type(i)) +
                                 ") has a non-finite or invalid coordinate or radius");
        const Aabb box = geometry.bounds(i);
        if (!box.finite() || box.empty())
            throw InputError("", 0,
                             "primitive " + std::to_string(i) + " (" +
                                 type_name(geometry.type(i)) +
                                 ") has a non-finite or empty bounding box");
        root.prims[i] = i;
        root.boxes[i] = box;
        m_bounds.extend(box);
    }
    root.cell = m_bounds;

    int max_depth = params.max_depth;
    if (max_depth <= 0)
        max_depth = static_cast<int>(
            std::lround(8.0 + 1.3 * std::log2(std::max<double>(1.0, n))));
    max_depth = std::min(max_depth, kMaxDepthCap);

    Subtree tree;
    if (n == 0) {
        tree.nodes.resize(1);
        tree.nodes[0].set_leaf(0, 0);
    } else {
        // Events sorted once (§4.3); afterwards lists are only split and merged.
        for (int k = 0; k < 3; ++k) {
            root.events[k].reserve(2 * n);
            for (std::uint32_t i = 0; i < n; ++i)
                add_events(root.events[k], root.boxes[i], k, i);
            tbb::parallel_sort(root.events[k].begin(), root.events[k].end(), event_less);
        }
        tree = Builder(geometry, params, max_depth).build(root, 0);
    }
    m_nodes = std::move(tree.nodes);
    m_prims = std::move(tree.prims);

    // Ropes, leaf cells and statistics in one pass
    m_leaf_index.assign(m_nodes.size(), kNoRope);
    const double root_area = surface_area(m_bounds);
    double depth_sum = 0.0, refs = 0.0;
    std::uint32_t nonempty = 0;
    struct Item {
        std::uint32_t node;
        Aabb cell;
        std::array<std::uint32_t, 6> ropes;
        int depth;
    };
    std::vector<Item> work;
    work.push_back(
        {0, m_bounds, {kNoRope, kNoRope, kNoRope, kNoRope, kNoRope, kNoRope}, 0});
    while (!work.empty()) {
        Item it = work.back();
        work.pop_back();
        const KdNode& nd = m_nodes[it.node];
        const double p = root_area > 0.0 ? surface_area(it.cell) / root_area : 0.0;
        ++m_stats.nodes;
        if (!nd.is_leaf()) {
            m_stats.sah_cost += params.cost_traversal * p;
            const int k = nd.axis();
            Item l = it, r = it;
            l.node = it.node + 1;
            r.node = nd.right_child();
            l.cell.hi[k] = nd.split();
            r.cell.lo[k] = nd.split();
            l.ropes[2 * k + 1] = r.node;
            r.ropes[2 * k] = l.node;
            l.depth = r.depth = it.depth + 1;
            work.push_back(r);
            work.push_back(l);
            continue;
        }
        // Leaf: push every rope down while the split does not cut the face
        // (Havran, Bittner, Žára 1998; Popov et al. 2007).
        LeafData data;
        data.cell = it.cell;
        for (int f = 0; f < 6; ++f) {
            const int a = f / 2;
            std::uint32_t r = it.ropes[f];
            while (r != kNoRope && !m_nodes[r].is_leaf()) {
                const KdNode& rn = m_nodes[r];
                const int b = rn.axis();
                const float s = rn.split();
                if (b == a)
                    r = (f & 1) ? r + 1 : rn.right_child();
                else if (s <= it.cell.lo[b])
                    r = rn.right_child();
                else if (s >= it.cell.hi[b])
                    r = r + 1;
                else
                    break;
            }
            data.ropes[f] = r;
        }
        m_leaf_index[it.node] = static_cast<std::uint32_t>(m_leaf_data.size());
        m_leaf_data.push_back(data);
        ++m_stats.leaves;
        const std::uint32_t count = nd.leaf_count();
        if (count == 0)
            ++m_stats.empty_leaves;
        else
            ++nonempty;
        refs += count;
        m_stats.max_refs_per_leaf = std::max(m_stats.max_refs_per_leaf, count);
        m_stats.max_depth = std::max(m_stats.max_depth, it.depth);
        depth_sum += it.depth;
        m_stats.sah_cost += params.cost_intersect * count * p;
    }
    m_stats.mean_leaf_depth = m_stats.leaves ? depth_sum / m_stats.leaves : 0.0;
    m_stats.refs_per_leaf = nonempty ? refs / nonempty : 0.0;
    m_stats.bytes = m_nodes.size() * sizeof(KdNode) +
                    m_prims.size() * sizeof(std::uint32_t) +
                    m_leaf_index.size() * sizeof(std::uint32_t) +
                    m_leaf_data.size() * sizeof(LeafData);
    m_stats.build_seconds = clock.seconds();
}

std::uint32_t KdTree::rope(std::uint32_t leaf, int face) const {
    return m_leaf_data[m_leaf_index[leaf]].ropes[face];
}

const Aabb& KdTree::leaf_cell(std::uint32_t leaf) const {
    return m_leaf_data[m_leaf_index[leaf]].cell;
}

Aabb KdTree::cell(std::uint32_t node) const {
    Aabb c = m_bounds;
    std::uint32_t n = 0;
    while (n != node) {
        const KdNode& nd = m_nodes[n];
        if (nd.is_leaf()) break;  // not reachable for valid ids
        if (node < nd.right_child()) {
            c.hi[nd.axis()] = nd.split();
            n = n + 1;
        } else {
            c.lo[nd.axis()] = nd.split();
            n = nd.right_child();
        }
    }
    return c;
}

}  // namespace lcts
