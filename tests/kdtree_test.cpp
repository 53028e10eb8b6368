// kd-tree builder: node encoding, input validation, tree invariants (every
// primitive reaching into a leaf's cell is in that leaf), ropes, statistics,
// independence of the thread count.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>

#include "lcts/scene/error.h"
#include "traverse_scenes.h"

namespace lcts {
namespace {

TEST(KdNode, EncodesAndRefusesValuesThatDoNotFit) {
    KdNode n;
    EXPECT_TRUE(n.is_leaf());
    n.set_interior(2, 1.5f, 12345);
    EXPECT_FALSE(n.is_leaf());
    EXPECT_EQ(n.axis(), 2);
    EXPECT_EQ(n.split(), 1.5f);
    EXPECT_EQ(n.right_child(), 12345u);
    n.set_leaf(7, (1u << 30) - 1);
    EXPECT_TRUE(n.is_leaf());
    EXPECT_EQ(n.leaf_count(), 7u);
    EXPECT_EQ(n.leaf_offset(), (1u << 30) - 1);
    EXPECT_THROW(n.set_leaf(1, 1u << 30), std::out_of_range);
    EXPECT_THROW(n.set_interior(0, 0.0f, 1u << 30), std::out_of_range);
    EXPECT_THROW(n.set_interior(3, 0.0f, 1), std::out_of_range);
    EXPECT_THROW(n.set_interior(0, std::numeric_limits<float>::quiet_NaN(), 1),
                 std::out_of_range);
}

TEST(KdTree, Presets) {
    const KdBuildParams paper = params_for(KdPreset::Paper);
    EXPECT_EQ(paper.max_depth, 16);
    EXPECT_EQ(paper.leaf_size, 2);
    const KdBuildParams def = params_for(KdPreset::Default);
    EXPECT_EQ(def.cost_traversal, 15.0f);
    EXPECT_EQ(def.cost_intersect, 20.0f);
    EXPECT_EQ(def.empty_bonus, 0.8f);
    EXPECT_EQ(def.max_depth, 0);
    EXPECT_TRUE(def.perfect_splits);
}

TEST(KdTree, RejectsNonFiniteInput) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    auto expect_rejected = [](const Geometry& g, const char* what) {
        try {
            KdTree tree(g, KdBuildParams::standard());
            ADD_FAILURE() << what << ": no error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("primitive 1"), std::string::npos)
                << what << ": " << e.what();
        }
    };
    {
        Geometry g;
        g.add_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
        g.add_triangle({0, 0, 0}, {nan, 0, 0}, {0, 1, 0});
        expect_rejected(g, "NaN triangle");
    }
    {
        Geometry g;
        g.add_sphere({0, 0, 0}, 1);
        g.add_sphere({0, 0, 0}, inf);
        expect_rejected(g, "infinite radius");
    }
    {
        Geometry g;
        g.add_sphere({0, 0, 0}, 1);
        g.add_sphere({inf, 0, 0}, 1);
        expect_rejected(g, "infinite centre");
    }
    {
        Geometry g;
        g.add_sphere({0, 0, 0}, 1);
        g.add_cone({0, 0, 0}, 1, {0, 0, nan}, 0.5f);
        expect_rejected(g, "NaN cone");
    }
    {
        Geometry g;
        g.add_sphere({0, 0, 0}, 1);
        g.add_cone({0, 0, 0}, nan, {0, 0, 1}, 0.5f);
        expect_rejected(g, "NaN cone radius");
    }
}

TEST(KdTree, EmptyGeometry) {
    Geometry g;
    const KdTree tree(g, KdBuildParams::standard());
    EXPECT_EQ(tree.nodes().size(), 1u);
    EXPECT_TRUE(tree.node(0).is_leaf());
    EXPECT_TRUE(tree.bounds().empty());
    EXPECT_EQ(tree.stats().leaves, 1u);
    EXPECT_EQ(tree.stats().empty_leaves, 1u);
    for (int f = 0; f < 6; ++f) EXPECT_EQ(tree.rope(0, f), KdTree::kNoRope);
}

// Checks the invariants of one tree; `what` names it in failure messages.
void check_invariants(const KdTree& tree, const char* what) {
    const Geometry& g = tree.geometry();
    const Aabb root = tree.bounds();
    const float tol = 1e-5f * (root.extent().maxCoeff() + root.hi.cwiseAbs().maxCoeff());
    std::uint32_t leaves = 0, empty = 0, refs = 0;
    int max_depth = 0;
    // Walk the tree: preorder layout, cells, depths.
    struct Item {
        std::uint32_t node;
        Aabb cell;
        int depth;
    };
    std::vector<Item> work{{0, root, 0}};
    std::vector<Aabb> cell_of(tree.nodes().size());
    std::vector<char> seen(tree.nodes().size(), 0);
    while (!work.empty()) {
        const Item it = work.back();
        work.pop_back();
        ASSERT_LT(it.node, tree.nodes().size()) << what;
        ASSERT_FALSE(seen[it.node]) << what << ": node reached twice";
        seen[it.node] = 1;
        cell_of[it.node] = it.cell;
        const Aabb c = tree.cell(it.node);
        EXPECT_TRUE(c.lo == it.cell.lo && c.hi == it.cell.hi)
            << what << " cell(" << it.node << ")";
        const KdNode& n = tree.node(it.node);
        if (n.is_leaf()) {
            ++leaves;
            refs += n.leaf_count();
            if (n.leaf_count() == 0) ++empty;
            max_depth = std::max(max_depth, it.depth);
            const Aabb& lc = tree.leaf_cell(it.node);
            EXPECT_TRUE(lc.lo == it.cell.lo && lc.hi == it.cell.hi) << what;
            continue;
        }
        EXPECT_GT(n.split(), it.cell.lo[n.axis()]) << what << ": flat child";
        EXPECT_LT(n.split(), it.cell.hi[n.axis()]) << what << ": flat child";
        EXPECT_GT(n.right_child(), it.node + 1) << what;
        Item l = it, r = it;
        l.node = it.node + 1;
        r.node = n.right_child();
        l.cell.hi[n.axis()] = n.split();
        r.cell.lo[n.axis()] = n.split();
        l.depth = r.depth = it.depth + 1;
        work.push_back(r);
        work.push_back(l);
    }
    for (char s : seen) EXPECT_TRUE(s) << what << ": unreachable node";
    const KdStats& st = tree.stats();
    EXPECT_EQ(st.nodes, tree.nodes().size()) << what;
    EXPECT_EQ(st.leaves, leaves) << what;
    EXPECT_EQ(st.nodes, 2 * leaves - 1) << what;
    EXPECT_EQ(st.empty_leaves, empty) << what;
    EXPECT_EQ(st.max_depth, max_depth) << what;
    EXPECT_GT(st.bytes, st.nodes * sizeof(KdNode)) << what;
    EXPECT_GT(st.sah_cost, 0.0) << what;
    if (leaves > empty) {
        EXPECT_NEAR(st.refs_per_leaf, double(refs) / (leaves - empty), 1e-9);
    }

    for (std::uint32_t id = 0; id < tree.nodes().size(); ++id) {
        if (!tree.node(id).is_leaf()) continue;
        const Aabb& cell = cell_of[id];
        const auto prims = tree.leaf_prims(id);
        const std::set<std::uint32_t> in_leaf(prims.begin(), prims.end());
        // Every primitive reaching into the open cell (by more than the
        // tolerance on every axis) is in the leaf.
        for (std::uint32_t p = 0; p < g.size(); ++p) {
            const Aabb cb = g.clipped_bounds(p, cell);
            if (cb.empty()) {
                // Perfect splits: a primitive that does not reach into the cell
                // is not listed.
                EXPECT_FALSE(in_leaf.count(p))
                    << what << ": primitive " << p << " listed in leaf " << id
                    << ", whose cell it does not reach";
                continue;
            }
            bool inside = true;
            for (int k = 0; k < 3; ++k)
                inside &= cb.lo[k] < cell.hi[k] - tol && cb.hi[k] > cell.lo[k] + tol;
            if (inside) {
                EXPECT_TRUE(in_leaf.count(p))
                    << what << ": primitive " << p << " missing from leaf " << id;
            }
        }
        // Listed primitives touch the cell.
        for (std::uint32_t p : prims)
            EXPECT_FALSE(g.bounds(p).intersection(cell).empty())
                << what << ": primitive " << p << " far from leaf " << id;
        // Ropes: the node across each face is adjacent and covers the face.
        for (int f = 0; f < 6; ++f) {
            const int a = f / 2;
            const std::uint32_t r = tree.rope(id, f);
            const float face = (f & 1) ? cell.hi[a] : cell.lo[a];
            if (r == KdTree::kNoRope) {
                EXPECT_EQ(face, (f & 1) ? root.hi[a] : root.lo[a])
                    << what << ": missing rope on an inner face";
                continue;
            }
            const Aabb rc = tree.cell(r);
            EXPECT_EQ((f & 1) ? rc.lo[a] : rc.hi[a], face)
                << what << ": rope not adjacent";
            for (int b = 0; b < 3; ++b) {
                if (b == a) continue;
                EXPECT_LE(rc.lo[b], cell.lo[b]) << what << ": rope does not cover face";
                EXPECT_GE(rc.hi[b], cell.hi[b]) << what << ": rope does not cover face";
            }
            // Pushed down as far as possible: an interior rope's split cuts the face.
            const KdNode& rn = tree.node(r);
            if (!rn.is_leaf()) {
                EXPECT_NE(rn.axis(), a) << what << ": rope could be pushed further";
                EXPECT_GT(rn.split(), cell.lo[rn.axis()]) << what;
                EXPECT_LT(rn.split(), cell.hi[rn.axis()]) << what;
            }
        }
    }
}

TEST(KdTree, InvariantsRandomSoup) {
    for (std::uint32_t seed : {1u, 2u}) {
        const Geometry g = test::random_soup(seed, 400);
        for (KdPreset p : {KdPreset::Paper, KdPreset::Default}) {
            const KdTree tree(g, params_for(p));
            SCOPED_TRACE("seed " + std::to_string(seed));
            check_invariants(tree, p == KdPreset::Paper ? "soup/paper" : "soup/default");
            if (p == KdPreset::Paper) {
                EXPECT_LE(tree.stats().max_depth, 16);
            }
        }
    }
}

TEST(KdTree, InvariantsDegenerateScenes) {
    check_invariants(KdTree(test::axis_quads(3, 150), KdBuildParams::standard()), "axis");
    check_invariants(KdTree(test::coplanar_quads(4), KdBuildParams::standard()),
                     "coplanar");
    check_invariants(KdTree(test::cube_grid(5, 4), KdBuildParams::paper()), "cubes");
    // All primitives in one plane: the root box is flat.
    Geometry flat;
    for (int i = 0; i < 20; ++i)
        test::add_axis_quad(flat, 1, 3.0f, float(i), float(i) + 1.5f, 0.0f,
                            float(i % 4) + 1);
    check_invariants(KdTree(flat, KdBuildParams::standard()), "flat");
}

TEST(KdTree, LeafSizeAndDepthLimits) {
    const Geometry g = test::random_soup(9, 2000);
    KdBuildParams p = KdBuildParams::standard();
    p.max_depth = 3;
    const KdTree shallow(g, p);
    EXPECT_LE(shallow.stats().max_depth, 3);
    EXPECT_LE(shallow.stats().leaves, 8u);
    const KdTree paper(g, KdBuildParams::paper());
    EXPECT_LE(paper.stats().max_depth, 16);
}

TEST(KdTree, IndependentOfThreadCount) {
    const Geometry g = test::random_soup(11, 20000);
    std::vector<KdNode> nodes1;
    std::vector<std::uint32_t> prims1;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        const KdTree t(g, KdBuildParams::standard());
        nodes1.assign(t.nodes().begin(), t.nodes().end());
        for (std::uint32_t i = 0; i < t.nodes().size(); ++i)
            if (t.node(i).is_leaf())
                for (auto p : t.leaf_prims(i)) prims1.push_back(p);
    }
    const KdTree t(g, KdBuildParams::standard());
    ASSERT_EQ(t.nodes().size(), nodes1.size());
    EXPECT_EQ(
        std::memcmp(t.nodes().data(), nodes1.data(), nodes1.size() * sizeof(KdNode)), 0);
    std::vector<std::uint32_t> prims;
    for (std::uint32_t i = 0; i < t.nodes().size(); ++i)
        if (t.node(i).is_leaf())
            for (auto p : t.leaf_prims(i)) prims.push_back(p);
    EXPECT_EQ(prims, prims1);
}

TEST(KdTree, SahPrefersSmallerCostThanLeaf) {
    // A split tree must be cheaper than one leaf holding everything.
    const Geometry g = test::random_soup(21, 3000);
    const KdTree tree(g, KdBuildParams::standard());
    EXPECT_LT(tree.stats().sah_cost, 20.0 * g.size());
    EXPECT_GT(tree.stats().leaves, 100u);
}

}  // namespace
}  // namespace lcts
