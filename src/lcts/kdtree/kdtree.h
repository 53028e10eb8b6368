#pragma once
// SAH kd-tree over a Geometry, with 8-byte nodes and stable node ids.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/util/enum_names.h"

namespace lcts {

/// One kd-tree node in 8 bytes. Interior: split position, axis (0..2) and the
/// index of the right child; the left child is the next node (implicit).
/// Leaf: primitive count and offset into the tree's primitive index array.
/// Node indices are stable ids used by traversal trees, LCTS entries and ropes.
class KdNode {
  public:
    static constexpr std::uint32_t kLeafFlag = 3;

    /// Makes an interior node; `right_child` must fit in 30 bits.
    void set_interior(int axis, float split, std::uint32_t right_child);
    /// Makes a leaf; `offset` must fit in 30 bits.
    void set_leaf(std::uint32_t count, std::uint32_t offset);

    bool is_leaf() const { return (m_bits & 3u) == kLeafFlag; }
    int axis() const { return static_cast<int>(m_bits & 3u); }
    float split() const { return m_split; }
    std::uint32_t right_child() const { return m_bits >> 2; }
    std::uint32_t leaf_offset() const { return m_bits >> 2; }
    std::uint32_t leaf_count() const { return m_count; }

  private:
    union {
        float m_split;
        std::uint32_t m_count;
    };
    std::uint32_t m_bits = kLeafFlag;
};
static_assert(sizeof(KdNode) == 8, "kd-tree nodes must be 8 bytes");

/// Builder parameters (SAH cost model, termination). One struct, named presets.
struct KdBuildParams {
    float cost_traversal = 15.0f;  ///< K_T
    float cost_intersect = 20.0f;  ///< K_I
    float empty_bonus = 0.8f;      ///< λ when one child is empty (1: no bonus)
    int max_depth = 0;             ///< 0: 8 + 1.3·log2 N
    int leaf_size = 0;           ///< make a leaf at <= leaf_size primitives (0: SAH only)
    bool perfect_splits = true;  ///< clip primitives to the voxel for candidates

    /// The paper's trees (§6): SAH, max depth 16, leaf at <= 2 objects (the SAH
    /// termination rule applies as well).
    static KdBuildParams paper();
    /// Wald–Havran SAH: K_T=15, K_I=20, λ=0.8, depth 8 + 1.3·log2 N, perfect splits.
    static KdBuildParams standard();
};

enum class KdPreset { Paper, Default };
/// The preset names of the command line and the stats.
inline constexpr NameTable<KdPreset, 2> kKdPresetNames{{
    {KdPreset::Paper, "paper"},
    {KdPreset::Default, "default"},
}};
KdBuildParams params_for(KdPreset preset);

/// Tree statistics, as printed by `radiosity info`.
struct KdStats {
    std::uint32_t nodes = 0, leaves = 0, empty_leaves = 0;
    int max_depth = 0;
    double mean_leaf_depth = 0.0;
    double refs_per_leaf = 0.0;  ///< mean primitive references per non-empty leaf
    std::uint32_t max_refs_per_leaf = 0;
    double sah_cost = 0.0;  ///< expected cost per ray (SAH model)
    std::size_t bytes = 0;  ///< nodes + index array + ropes
    double build_seconds = 0.0;
};

/// SAH kd-tree over a Geometry (Wald & Havran 2006).
///
/// Build: events sorted once, then split and merged per node (O(N log N));
/// perfect splits clip straddling primitives to each child's cell
/// (Geometry::clipped_bounds). Split planes lie strictly inside their cell (no
/// flat children). A primitive goes left when its (clipped) box ends at or
/// before the plane, right when it starts at or after it, to both sides when it
/// straddles; a planar primitive lying in the plane goes to the side with the
/// lower SAH cost. So a primitive that only touches a split plane is stored on
/// its own side only; the traversals visit both children whenever the ray
/// touches the plane (see traverse.h). Termination: max depth, leaf size, or no
/// split cheaper than K_I·N (tested without the empty bonus). Large subtrees are
/// built in parallel with TBB; the result does not depend on the thread count.
/// Layout: depth-first preorder, left child = parent + 1; leaf primitive ids are
/// sorted ascending. The tree keeps a pointer to `geometry`, which must outlive it.
class KdTree {
  public:
    /// Builds the tree. Throws lcts::InputError (naming the primitive id) when a
    /// primitive has a non-finite coordinate or radius, a negative radius, a
    /// zero-length cone axis, or an empty bounding box. An empty geometry gives a
    /// single empty leaf with an empty box. Depth is capped at 60.
    KdTree(const Geometry& geometry, const KdBuildParams& params);

    const Geometry& geometry() const { return *m_geometry; }
    const Aabb& bounds() const { return m_bounds; }
    static constexpr std::uint32_t root() { return 0; }
    const KdNode& node(std::uint32_t id) const { return m_nodes[id]; }
    std::span<const KdNode> nodes() const { return m_nodes; }
    /// Primitive ids of a leaf.
    std::span<const std::uint32_t> leaf_prims(std::uint32_t leaf) const {
        const KdNode& n = m_nodes[leaf];
        return {m_prims.data() + n.leaf_offset(), n.leaf_count()};
    }
    const KdStats& stats() const { return m_stats; }

    /// Ropes (Havran–Bittner–Žára): for leaf `leaf`, the node across face f
    /// (f = 2·axis + (0: low side, 1: high side)), or kNoRope at the scene box.
    /// Each rope is pushed down to the deepest node whose cell still covers the
    /// whole face: an interior rope target's split cuts the face.
    static constexpr std::uint32_t kNoRope = 0xffffffffu;
    std::uint32_t rope(std::uint32_t leaf, int face) const;
    /// The cell of any node (computed on demand by descending from the root).
    Aabb cell(std::uint32_t node) const;
    /// Cell of a leaf, stored with the ropes.
    const Aabb& leaf_cell(std::uint32_t leaf) const;

  private:
    const Geometry* m_geometry;
    Aabb m_bounds;
    std::vector<KdNode> m_nodes;
    std::vector<std::uint32_t> m_prims;
    KdStats m_stats;
    // Ropes: per node id, an index into m_leaf_data (leaves only).
    struct LeafData {
        std::uint32_t ropes[6];
        Aabb cell;
    };
    std::vector<std::uint32_t> m_leaf_index;
    std::vector<LeafData> m_leaf_data;
};

}  // namespace lcts
