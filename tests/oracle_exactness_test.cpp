// Every kd-based visibility oracle (kd, rope, shaft with box and polygon
// shafts, hlcts) gives exactly the kd oracle's answer: per segment (one-sample
// queries) and per link, for top-level links and for refined links that start
// from their parent's state. Where a scene is small enough, every answer is
// also checked against brute force: the same segments tested against every
// primitive.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <utility>

#include "lcts/kdtree/kdtree.h"
#include "lcts/lcts/lcts.h"
#include "lcts/scene/load.h"
#include "lcts/shaft/shaft.h"
#include "lcts/visibility/hlcts_oracle.h"
#include "lcts/visibility/kd_oracle.h"
#include "lcts/visibility/shaft_oracle.h"
#include "scenes/room/room.h"
#include "test_util.h"

namespace lcts {
namespace {

using Quad = std::array<Vec3, 4>;

// The sub-quad of a convex quad at parametric rectangle [u0,u1]×[v0,v1]
// (bilinear corners; planar because the quad is planar).
Quad sub_quad(std::span<const Vec3> q, float u0, float u1, float v0, float v1) {
    auto at = [&](float u, float v) {
        return Vec3((1 - u) * (1 - v) * q[0] + u * (1 - v) * q[1] + u * v * q[2] +
                    (1 - u) * v * q[3]);
    };
    return {at(u0, v0), at(u1, v0), at(u1, v1), at(u0, v1)};
}

// Quadrant k (0..3: u from bit 0, v from bit 1) of a convex quad, as the
// solver's quadtree splits it.
Quad quadrant(std::span<const Vec3> q, int k) {
    const float u0 = 0.5f * (k & 1), v0 = 0.5f * (k >> 1);
    return sub_quad(q, u0, u0 + 0.5f, v0, v0 + 0.5f);
}

// The link's segments' blocked flags, every segment tested against every
// primitive but the link's own two.
std::vector<std::uint8_t> brute_force_blocked(const Geometry& g,
                                              const VisibilityQuery& q) {
    const LinkSamples s = link_samples(q);
    const std::vector<Ray> segments(s.segments.begin(), s.segments.end());
    std::vector<std::uint8_t> blocked(segments.size(), 0);
    for (std::size_t i = 0; i < segments.size(); ++i)
        for (std::uint32_t p = 0; p < g.size() && !blocked[i]; ++p) {
            float t = 0.0f;
            if (p != q.receiver.prim && p != q.source.prim &&
                g.intersect(p, segments[i], t))
                blocked[i] = 1;
        }
    return blocked;
}

// The link's visibility from brute_force_blocked, weighed as the oracles weigh
// it.
float brute_force_visibility(const Geometry& g, const VisibilityQuery& q) {
    const std::vector<std::uint8_t> blocked = brute_force_blocked(g, q);
    const LinkSamples s = link_samples(q);
    return weighted_visibility(s.weight, blocked);
}

// The flags `oracle` reports for the segments of `q` (VisibilityQuery::
// blocked_out); 2 where it reports none.
std::vector<std::uint8_t> reported_blocked(const VisibilityOracle& oracle,
                                           VisibilityQuery q) {
    std::vector<std::uint8_t> flags(static_cast<std::size_t>(q.samples), 2);
    q.blocked_out = flags;
    OracleCounters counters;
    oracle.query(q, counters);
    return flags;
}

// What a set of compared links covered.
struct Compared {
    int queries = 0;
    int visible = 0, blocked = 0, partial = 0;  // top-level answers by kind
    int brute_force = 0;                        // queries checked by brute force
};

struct Oracles {
    /// With `brute` set, every kd answer is also checked against brute force
    /// over that geometry.
    explicit Oracles(const KdTree& tree, const Geometry* brute = nullptr)
        : brute(brute),
          kd(tree),
          rope(tree, KdTraversal::Ropes),
          shaft_box(tree, ShaftKind::Box),
          shaft_poly(tree, ShaftKind::Polygon),
          hlcts(tree),
          hlcts_plain(tree, LctsFlags{false, false, false}, false) {}
    const Geometry* brute;
    KdOracle kd;
    KdOracle rope;
    ShaftOracle shaft_box, shaft_poly;
    // With the §4.3 improvements; without them, and with the packet walk's
    // scalar path.
    HlctsOracle hlcts, hlcts_plain;
};

// Compares all oracles on the link receiver ← source and on its four children
// (receiver split in four), the children starting from their parent's state.
void check_link(const Oracles& o, const Quad& r, std::uint32_t rprim, const Quad& s,
                std::uint32_t sprim, std::uint64_t seed, int samples,
                Compared& compared) {
    // The kd answer, checked against brute force when the oracles carry the
    // geometry.
    auto kd_answer = [&](const VisibilityQuery& query, const char* what) {
        OracleCounters counters;
        const float v = o.kd.query(query, counters).visibility;
        if (o.brute) {
            EXPECT_EQ(v, brute_force_visibility(*o.brute, query))
                << "kd against brute force, " << what << ", seed " << seed;
            ++compared.brute_force;
        }
        return v;
    };
    VisibilityQuery q;
    q.receiver = {r, rprim};
    q.source = {s, sprim};
    q.samples = samples;
    q.seed = seed;
    OracleCounters c;
    const float expected = kd_answer(q, "link");
    compared.visible += expected == 1.0f;
    compared.blocked += expected == 0.0f;
    compared.partial += expected > 0.0f && expected < 1.0f;
    EXPECT_EQ(o.rope.query(q, c).visibility, expected) << "rope, seed " << seed;
    const VisibilityAnswer box = o.shaft_box.query(q, c);
    const VisibilityAnswer poly = o.shaft_poly.query(q, c);
    EXPECT_EQ(box.visibility, expected) << "box shaft, seed " << seed;
    EXPECT_EQ(poly.visibility, expected) << "polygon shaft, seed " << seed;
    {
        // The same from the lists and shaft gathered beforehand, in any order.
        Shaft shaft;
        OracleCounters gathering;
        ShaftCandidates lists =
            o.shaft_poly.candidates(q.receiver, q.source, gathering, nullptr, &shaft);
        std::reverse(lists.blockers.begin(), lists.blockers.end());
        EXPECT_EQ(o.shaft_poly.query_with(q, lists, shaft, c).visibility, expected)
            << "polygon shaft from gathered lists, seed " << seed;
    }
    const VisibilityAnswer hl = o.hlcts.query(q, c);
    const VisibilityAnswer hl_plain = o.hlcts_plain.query(q, c);
    EXPECT_EQ(hl.visibility, expected) << "hlcts, seed " << seed;
    EXPECT_EQ(hl_plain.visibility, expected)
        << "hlcts without improvements, seed " << seed;
    // A partly blocked link's segments were cast: every backend reports kd's
    // flags for them, and kd brute force's.
    if (expected > 0.0f && expected < 1.0f) {
        const std::vector<std::uint8_t> kd_flags = reported_blocked(o.kd, q);
        if (o.brute) {
            EXPECT_EQ(kd_flags, brute_force_blocked(*o.brute, q))
                << "kd flags against brute force, seed " << seed;
        }
        const std::pair<const VisibilityOracle*, const char*> others[] = {
            {&o.rope, "rope"},
            {&o.shaft_box, "box shaft"},
            {&o.shaft_poly, "polygon shaft"},
            {&o.hlcts, "hlcts"},
            {&o.hlcts_plain, "hlcts without improvements"}};
        for (const auto& [oracle, name] : others)
            EXPECT_EQ(reported_blocked(*oracle, q), kd_flags)
                << name << " flags, seed " << seed;
    }
    ++compared.queries;
    for (int child = 0; child < 4; ++child) {
        const Quad rc = quadrant(r, child);
        VisibilityQuery cq = q;
        cq.receiver = {rc, rprim};
        cq.seed = seed * 4 + child + 1;
        const float child_expected = kd_answer(cq, "child");
        EXPECT_EQ(o.rope.query(cq, c).visibility, child_expected)
            << "rope child, seed " << seed;
        cq.parent = box.state.get();
        EXPECT_EQ(o.shaft_box.query(cq, c).visibility, child_expected)
            << "box shaft child, seed " << seed;
        cq.parent = poly.state.get();
        EXPECT_EQ(o.shaft_poly.query(cq, c).visibility, child_expected)
            << "polygon shaft child, seed " << seed;
        cq.parent = hl_plain.state.get();
        EXPECT_EQ(o.hlcts_plain.query(cq, c).visibility, child_expected)
            << "hlcts child without improvements, seed " << seed;
        cq.parent = hl.state.get();
        const VisibilityAnswer hl_child = o.hlcts.query(cq, c);
        EXPECT_EQ(hl_child.visibility, child_expected) << "hlcts child, seed " << seed;
        ++compared.queries;
        // Grandchildren: split the source of the child link (both corner sets
        // now mix shared and new histories).
        for (int g = 0; g < 4; ++g) {
            const Quad sc = quadrant(s, g);
            VisibilityQuery gq = cq;
            gq.source = {sc, sprim};
            gq.seed = cq.seed * 4 + g + 1;
            gq.parent = nullptr;
            const float grand_expected = kd_answer(gq, "grandchild");
            EXPECT_EQ(o.rope.query(gq, c).visibility, grand_expected)
                << "rope grandchild, seed " << seed;
            gq.parent = hl_child.state.get();
            EXPECT_EQ(o.hlcts.query(gq, c).visibility, grand_expected)
                << "hlcts grandchild, seed " << seed;
            ++compared.queries;
        }
    }
}

// A random element of quad q: the whole quad a third of the time (touching its
// neighbours), a sliver along one of its edges or a corner square at one of its
// vertices a sixth of the time each (segments along edges and through
// vertices), otherwise a random sub-rectangle.
Quad edge_element(std::span<const Vec3> q, std::mt19937& rng) {
    std::uniform_real_distribution<float> u(0, 1);
    constexpr float thin = 1e-3f;
    const int kind = static_cast<int>(rng() % 6);
    const int side = static_cast<int>(rng() % 4);
    const float lo = side & 1 ? 1 - thin : 0, hi = side & 1 ? 1 : thin;
    switch (kind) {
        case 0:
        case 1:
            return sub_quad(q, 0, 1, 0, 1);
        case 2:
            return side < 2 ? sub_quad(q, lo, hi, 0, 1) : sub_quad(q, 0, 1, lo, hi);
        case 3: {
            const float v0 = side < 2 ? 0 : 1 - thin;
            return sub_quad(q, lo, hi, v0, v0 + thin);
        }
        default: {
            const float u0 = 0.9f * u(rng), v0 = 0.9f * u(rng);
            return sub_quad(q, u0, u0 + 0.1f * (1 + u(rng)) * (1 - u0), v0,
                            v0 + 0.1f * (1 + u(rng)) * (1 - v0));
        }
    }
}

// Random pairs of the scene's quad primitives, facing or not, an edge_element
// of each; with `brute`, every kd answer also against brute force. Returns
// what the links covered.
Compared check_scene_links(const Geometry& g, const KdTree& tree, unsigned seed,
                           int links, int samples, bool brute = false) {
    std::vector<std::uint32_t> quads;
    for (std::uint32_t p = 0; p < g.size(); ++p)
        if (g.type(p) == PrimType::Polygon && g.polygon(p).count == 4) quads.push_back(p);
    EXPECT_GE(quads.size(), 2u);
    if (quads.size() < 2) return {};
    const Oracles o(tree, brute ? &g : nullptr);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1);
    Compared compared;
    int pairs = 0;
    for (int i = 0; i < links; ++i) {
        const std::uint32_t a = quads[rng() % quads.size()],
                            b = quads[rng() % quads.size()];
        if (a == b) continue;
        ++pairs;
        auto element = [&](std::uint32_t p) {
            return edge_element(g.polygon_vertices(p), rng);
        };
        const Quad ea = element(a), eb = element(b);
        check_link(o, ea, a, eb, b, seed * 100003ull + i, samples, compared);
    }
    // Each link: itself, 4 children and 16 grandchildren, all compared.
    EXPECT_GT(pairs, links * 9 / 10);
    EXPECT_EQ(compared.queries, 21 * pairs);
    if (brute) {
        EXPECT_EQ(compared.brute_force, 21 * pairs);
    }
    return compared;
}

// The links compared must include visible, blocked and partly blocked ones.
void expect_every_kind(const Compared& c, const char* what) {
    EXPECT_GT(c.visible, 0) << what << ": no fully visible link";
    EXPECT_GT(c.blocked, 0) << what << ": no blocked link";
    EXPECT_GT(c.partial, 0) << what << ": no partly blocked link";
}

TEST(VisibilityOracles, CornellBoxPerSegmentAndPerLink) {
    const Scene scene = load_scene(test::source_dir() / "scenes" / "cornell-box.obj");
    const KdTree tree(scene.geometry, KdBuildParams::standard());
    check_scene_links(scene.geometry, tree, 1, 2000, 1, true);
    expect_every_kind(check_scene_links(scene.geometry, tree, 2, 400, 64, true),
                      "Cornell box");
}

// The boundary segments of a link, every corner of r to every corner of s.
std::vector<Ray> corner_segments(std::span<const Vec3> r, std::span<const Vec3> s) {
    std::vector<Ray> rays;
    for (const Vec3& a : r)
        for (const Vec3& b : s) rays.push_back(Ray{a, b - a, 0.0f, 1.0f});
    return rays;
}

// The two cuts have the same entries: cells, planes and kinds, in order.
void expect_same_cut(const Lcts& a, const Lcts& b, const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const LctsEntry &x = a.entries()[i], &y = b.entries()[i];
        EXPECT_EQ(x.node, y.node) << what << ", entry " << i;
        EXPECT_EQ(x.last, y.last) << what << ", entry " << i;
        EXPECT_EQ(x.entry_plane, y.entry_plane) << what << ", entry " << i;
        EXPECT_EQ(x.exit_plane, y.exit_plane) << what << ", entry " << i;
        EXPECT_EQ(x.last_entry_plane, y.last_entry_plane) << what << ", entry " << i;
        EXPECT_EQ(x.leaf, y.leaf) << what << ", entry " << i;
        EXPECT_EQ(x.empty, y.empty) << what << ", entry " << i;
    }
    EXPECT_EQ(a.initial_leaves(), b.initial_leaves()) << what;
}

// Lcts::build_segments, which takes the boundary segments down the tree
// together and records nothing, makes the paper's cut: the one Lcts::build
// matches from the segments' recorded traversal trees, for links and for
// their children refined from the parent's cut (§4.2.3), whose histories are
// recorded from that cut. Pairs of the Cornell box's and a room's quads, whole
// and as edge elements; most cuts must descend below the root.
TEST(VisibilityOracles, BoundarySegmentsTakenTogetherGiveThePapersCut) {
    const auto room = std::filesystem::temp_directory_path() / "lcts_cut_room.obj";
    scenes::write_room({30, 2}, room);
    for (const auto& path : {test::source_dir() / "scenes" / "cornell-box.obj",
                             std::filesystem::path(room)}) {
        const Scene scene = load_scene(path);
        const Geometry& g = scene.geometry;
        const KdTree tree(g, KdBuildParams::standard());
        std::vector<std::uint32_t> quads;
        for (std::uint32_t p = 0; p < g.size(); ++p)
            if (g.type(p) == PrimType::Polygon && g.polygon(p).count == 4)
                quads.push_back(p);
        std::mt19937 rng(7);
        const LctsFlags flags;
        int links = 0, descended = 0;
        for (int i = 0; i < 300; ++i) {
            const std::uint32_t a = quads[rng() % quads.size()],
                                b = quads[rng() % quads.size()];
            if (a == b) continue;
            const Quad r = edge_element(g.polygon_vertices(a), rng);
            const Quad s = edge_element(g.polygon_vertices(b), rng);
            const std::vector<Ray> rays = corner_segments(r, s);
            std::vector<std::unique_ptr<TraversalTree>> trees;
            std::vector<HistoryRef> histories;
            TraversalCounters tc;
            for (const Ray& ray : rays) {
                trees.push_back(std::make_unique<TraversalTree>());
                record_traversal(tree, ray, RecordMode::FullSegment, *trees.back(), tc);
                histories.push_back({trees.back().get(), -1});
            }
            const Lcts recorded = Lcts::build(tree, rays, histories, nullptr, flags);
            const Lcts together = Lcts::build_segments(tree, rays, nullptr, flags, tc);
            expect_same_cut(recorded, together, "link");
            ++links;
            descended += !together.trivial();
            for (int child = 0; child < 4; ++child) {
                const std::vector<Ray> child_rays =
                    corner_segments(quadrant(r, child), quadrant(s, 3 - child));
                std::vector<std::unique_ptr<TraversalTree>> child_trees;
                std::vector<HistoryRef> child_histories;
                for (const Ray& ray : child_rays) {
                    child_trees.push_back(std::make_unique<TraversalTree>());
                    record_lcts_segment(tree, ray, recorded, *child_trees.back(), tc);
                    child_histories.push_back({child_trees.back().get(), -1});
                }
                expect_same_cut(
                    Lcts::build(tree, child_rays, child_histories, &recorded, flags),
                    Lcts::build_segments(tree, child_rays, &together, flags, tc),
                    "child");
            }
        }
        EXPECT_GT(links, 250) << path;
        EXPECT_GT(descended, links / 2) << path;
    }
}

TEST(VisibilityOracles, ClutteredRoomPerSegmentAndPerLink) {
    const auto path = std::filesystem::temp_directory_path() / "lcts_oracles_room.obj";
    scenes::write_room({60, 4}, path);
    const Scene scene = load_scene(path);
    for (KdPreset preset : {KdPreset::Paper, KdPreset::Default}) {
        const KdTree tree(scene.geometry, params_for(preset));
        check_scene_links(scene.geometry, tree, 3, 800, 1);
        expect_every_kind(check_scene_links(scene.geometry, tree, 4, 200, 64), "room");
    }
}

// Small rooms over several seeds, every answer also against brute force: walls
// and floor touching every box, shelf boards 2 mm from their panels, faces on
// the kd-tree's split planes (the boxes' axis-aligned faces and the walls).
// All pairs, also those that do not face each other: between coplanar faces of
// a shelf (a board's underside and a box top in the same plane, y = 1.95) the
// segments run within a rounding of a split plane (see
// Traverse.SegmentInASplitPlaneMeetsAnEdge).
TEST(VisibilityOracles, RoomsOverSeedsAgainstBruteForce) {
    for (std::uint32_t seed : {1u, 2u, 3u, 4u}) {
        SCOPED_TRACE("room seed " + std::to_string(seed));
        const auto path = std::filesystem::temp_directory_path() /
                          ("lcts_oracles_room_" + std::to_string(seed) + ".obj");
        scenes::write_room({8, seed}, path);
        const Scene scene = load_scene(path);
        const KdTree tree(scene.geometry, KdBuildParams::standard());
        check_scene_links(scene.geometry, tree, 10 + seed, 200, 1, true);
        expect_every_kind(
            check_scene_links(scene.geometry, tree, 20 + seed, 80, 16, true),
            "small room");
    }
}

// The quads of `tree`'s geometry that lie in one of its split planes (every
// vertex's coordinate on the split axis equal to the split), by plane.
std::map<std::pair<int, float>, std::vector<std::uint32_t>> quads_in_split_planes(
    const KdTree& tree) {
    const Geometry& g = tree.geometry();
    std::set<std::pair<int, float>> planes;
    for (const KdNode& n : tree.nodes())
        if (!n.is_leaf()) planes.insert({n.axis(), n.split()});
    std::map<std::pair<int, float>, std::vector<std::uint32_t>> out;
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        if (g.type(p) != PrimType::Polygon || g.polygon(p).count != 4) continue;
        const auto v = g.polygon_vertices(p);
        for (int k = 0; k < 3; ++k) {
            const bool flat = std::all_of(v.begin(), v.end(),
                                          [&](const Vec3& x) { return x[k] == v[0][k]; });
            if (flat && planes.count({k, v[0][k]})) out[{k, v[0][k]}].push_back(p);
        }
    }
    return out;
}

// Links between coplanar quads lying in a split plane of the tree: their
// segments run in the plane (within the rounding of the sample points), along
// the quads' edges (slivers) and through their vertices (corners), and graze
// every primitive touching the plane from either side. Every oracle against
// brute force.
TEST(VisibilityOracles, SegmentsInSplitPlanesAgainstBruteForce) {
    const auto path = std::filesystem::temp_directory_path() / "lcts_oracles_planes.obj";
    scenes::write_room({8, 1}, path);
    const Scene scene = load_scene(path);
    const Geometry& g = scene.geometry;
    const KdTree tree(g, KdBuildParams::standard());
    const Oracles o(tree, &g);
    std::mt19937 rng(7);
    Compared compared;
    int links = 0, planes = 0;
    for (const auto& [plane, quads] : quads_in_split_planes(tree)) {
        if (quads.size() < 2) continue;
        ++planes;
        // Up to 8 pairs per plane, spread over the plane's quads.
        for (int i = 0; i < 8; ++i) {
            const std::size_t ia = rng() % quads.size();
            const std::size_t ib = (ia + 1 + rng() % (quads.size() - 1)) % quads.size();
            const std::uint32_t a = quads[ia], b = quads[ib];
            check_link(o, edge_element(g.polygon_vertices(a), rng), a,
                       edge_element(g.polygon_vertices(b), rng), b, 500 + links, 4,
                       compared);
            ++links;
        }
    }
    EXPECT_GE(planes, 5);
    EXPECT_EQ(compared.brute_force, 21 * links);
    EXPECT_GT(compared.visible, 0);
    EXPECT_GT(compared.blocked + compared.partial, 0);
}

TEST(VisibilityOracles, RandomSoupsAroundRandomShafts) {
    for (unsigned seed = 1; seed <= 20; ++seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> u(-1, 1), u01(0, 1);
        Geometry g;
        // Two link quads first, then clutter: small triangles, spheres, quads.
        auto random_quad = [&](float size) {
            const Vec3 c(u(rng), u(rng), u(rng));
            const Vec3 a = Vec3(u(rng), u(rng), u(rng)).normalized() * size;
            Vec3 b = Vec3(u(rng), u(rng), u(rng));
            b = (b - b.dot(a) / a.squaredNorm() * a).normalized() * size;
            return Quad{c - a - b, c + a - b, c + a + b, c - a + b};
        };
        const Quad r = random_quad(0.3f), s = random_quad(0.3f);
        const std::uint32_t rp = g.add_polygon(r), sp = g.add_polygon(s);
        for (int i = 0; i < 300; ++i) {
            const Vec3 c(u(rng), u(rng), u(rng));
            switch (i % 3) {
                case 0:
                    g.add_triangle(c, c + 0.1f * Vec3(u(rng), u(rng), u(rng)),
                                   c + 0.1f * Vec3(u(rng), u(rng), u(rng)));
                    break;
                case 1:
                    g.add_sphere(c, 0.02f + 0.05f * u01(rng));
                    break;
                default: {
                    // Axis-aligned quads: zero-thickness boxes on split planes.
                    const float h = 0.05f + 0.1f * u01(rng);
                    const int k = static_cast<int>(rng() % 3);
                    std::array<Vec3, 4> q;
                    for (int j = 0; j < 4; ++j) {
                        q[j] = c;
                        q[j][(k + 1) % 3] += (j == 1 || j == 2) ? h : 0;
                        q[j][(k + 2) % 3] += (j >= 2) ? h : 0;
                    }
                    g.add_polygon(q);
                }
            }
        }
        const KdTree tree(g, KdBuildParams::standard());
        const Oracles o(tree, &g);
        // Brute force for 64 samples on the first soups only (it tests every
        // primitive: 300 per segment).
        const Oracles o64(tree, seed <= 5 ? &g : nullptr);
        Compared compared;
        for (int i = 0; i < 40; ++i)
            check_link(o, r, rp, s, sp, seed * 1000 + i, 1, compared);
        for (int i = 0; i < 10; ++i)
            check_link(o64, r, rp, s, sp, seed * 1000 + i, 64, compared);
    }
}

TEST(VisibilityOracles, DegenerateShafts) {
    // Thin axis-aligned shafts, shafts lying along split planes, adjacent
    // patches at right angles, and a blocker spanning the whole shaft.
    Geometry g;
    const Quad floor{Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 0, 0)};    // +y
    const Quad wall{Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 1, 1), Vec3(0, 0, 1)};     // +x
    const Quad ceiling{Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(0, 1, 1)};  // -y
    const Quad neighbour{Vec3(1, 0, 0), Vec3(1, 0, 1), Vec3(2, 0, 1), Vec3(2, 0, 0)};
    const Quad blocker{Vec3(-1, 0.5f, -1), Vec3(-1, 0.5f, 2), Vec3(2, 0.5f, 2),
                       Vec3(2, 0.5f, -1)};
    const Quad half{Vec3(0, 0.5f, 0), Vec3(0, 0.5f, 0.5f), Vec3(0.5f, 0.5f, 0.5f),
                    Vec3(0.5f, 0.5f, 0)};
    const std::uint32_t fp = g.add_polygon(floor), wp = g.add_polygon(wall);
    const std::uint32_t cp = g.add_polygon(ceiling);
    g.add_polygon(neighbour);
    const KdTree open_tree(g, KdBuildParams::standard());
    {
        const Oracles o(open_tree, &g);
        Compared compared;
        for (int i = 0; i < 50; ++i) {
            check_link(o, floor, fp, wall, wp, i, 1 + i % 17, compared);
            check_link(o, floor, fp, ceiling, cp, i, 1 + i % 17, compared);
            // A thin shaft between slivers of floor and ceiling.
            const Quad a = sub_quad(floor, 0.5f, 0.5001f, 0.2f, 0.8f);
            const Quad b = sub_quad(ceiling, 0.5f, 0.5001f, 0.2f, 0.8f);
            check_link(o, a, fp, b, cp, i, 16, compared);
        }
    }
    Geometry blocked = g;
    blocked.add_polygon(blocker);
    blocked.add_polygon(half);
    const KdTree tree(blocked, KdBuildParams::paper());
    const Oracles o(tree, &blocked);
    Compared compared;
    for (int i = 0; i < 50; ++i) {
        check_link(o, floor, fp, ceiling, cp, i, 16, compared);
        check_link(o, floor, fp, wall, wp, i, 16, compared);
    }
    // The full blocker decides the floor–ceiling link without casting.
    VisibilityQuery q;
    q.receiver = {floor, fp};
    q.source = {ceiling, cp};
    q.samples = 64;
    OracleCounters c;
    EXPECT_EQ(o.shaft_poly.query(q, c).visibility, 0.0f);
    EXPECT_EQ(c.links_without_rays, 1u);
    EXPECT_EQ(c.rays, 0u);
    // Without blockers, elements clear of the walls are decided without rays;
    // whole patches touch the wall and the coplanar neighbour, whose segments
    // are then tested exactly.
    const Oracles open(open_tree);
    const Quad inner_floor = sub_quad(floor, 0.25f, 0.75f, 0.25f, 0.75f);
    const Quad inner_ceiling = sub_quad(ceiling, 0.25f, 0.75f, 0.25f, 0.75f);
    VisibilityQuery inner = q;
    inner.receiver = {inner_floor, fp};
    inner.source = {inner_ceiling, cp};
    OracleCounters c2;
    EXPECT_EQ(open.shaft_poly.query(inner, c2).visibility, 1.0f);
    EXPECT_EQ(c2.rays, 0u);
    EXPECT_EQ(c2.links_without_rays, 1u);
    OracleCounters c3;
    EXPECT_EQ(open.shaft_poly.query(q, c3).visibility, 1.0f);
    EXPECT_EQ(c3.rays, 64u);
}

// Volume queries (cluster links) in small rooms over seeds: each end is one to
// eight quads and its box theirs; each segment runs from a point of a quad of
// one end to a point of a quad of the other and ignores those two. Every
// backend flags the segments as brute force does. Ends of one quad each
// (flat boxes: 16 corner pairs against 64 segments) build HLCTS cuts and let
// both shaft-based backends decide without casting.
TEST(VisibilityOracles, VolumeQueriesAgainstBruteForce) {
    OracleCounters shaft_counters, hlcts_counters;
    int blocked_segments = 0, open_segments = 0;
    for (std::uint32_t seed : {1u, 2u, 3u}) {
        SCOPED_TRACE("room seed " + std::to_string(seed));
        const auto path = std::filesystem::temp_directory_path() /
                          ("lcts_oracles_volumes_" + std::to_string(seed) + ".obj");
        scenes::write_room({8, seed}, path);
        const Scene scene = load_scene(path);
        const Geometry& g = scene.geometry;
        const KdTree tree(g, KdBuildParams::standard());
        const Oracles o(tree);
        std::vector<std::uint32_t> quads;
        for (std::uint32_t p = 0; p < g.size(); ++p)
            if (g.type(p) == PrimType::Polygon && g.polygon(p).count == 4)
                quads.push_back(p);
        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> u(0, 1);
        for (int trial = 0; trial < 150; ++trial) {
            const int sizes[] = {1, 1, 3, 8};
            auto end = [&](std::vector<std::uint32_t>& prims, Aabb& box) {
                const int k = sizes[rng() % 4];
                for (int i = 0; i < k; ++i) {
                    const std::uint32_t p = quads[rng() % quads.size()];
                    prims.push_back(p);
                    for (const Vec3& v : g.polygon_vertices(p)) box.extend(v);
                }
            };
            std::vector<std::uint32_t> a, b;
            VolumeQuery q;
            end(a, q.receiver_box);
            end(b, q.source_box);
            const int counts[] = {4, 16, 64};
            const int n = counts[rng() % 3];
            std::vector<Ray> segments;
            std::vector<IgnorePrims> ignore;
            for (int i = 0; i < n; ++i) {
                const std::uint32_t pa = a[rng() % a.size()], pb = b[rng() % b.size()];
                if (pa == pb) continue;
                const Vec3 x =
                    sample_convex_polygon(g.polygon_vertices(pa), u(rng), u(rng));
                const Vec3 y =
                    sample_convex_polygon(g.polygon_vertices(pb), u(rng), u(rng));
                segments.push_back(Ray{x, y - x, 0.0f, 1.0f});
                ignore.emplace_back(pa, pb);
            }
            q.segments = segments;
            q.ignore = ignore;
            std::vector<std::uint8_t> expected(segments.size());
            TraversalCounters tc;
            for (std::size_t i = 0; i < segments.size(); ++i) {
                expected[i] = any_hit_brute(g, segments[i], tc, ignore[i]) ? 1 : 0;
                (expected[i] ? blocked_segments : open_segments) += 1;
            }
            OracleCounters c;
            auto check = [&](const VisibilityOracle& oracle, OracleCounters& counters,
                             const char* what) {
                std::vector<std::uint8_t> flags(segments.size(), 2);
                oracle.query_volumes(q, flags, counters);
                EXPECT_EQ(flags, expected) << what << ", trial " << trial;
            };
            check(o.kd, c, "kd");
            check(o.rope, c, "rope");
            check(o.shaft_box, shaft_counters, "box shaft");
            check(o.shaft_poly, c, "polygon shaft");
            check(o.hlcts, hlcts_counters, "hlcts");
            check(o.hlcts_plain, c, "hlcts without improvements");
        }
    }
    EXPECT_GT(blocked_segments, 0);
    EXPECT_GT(open_segments, 0);
    EXPECT_GT(hlcts_counters.boundary_rays, 0u);  // cuts were built
    EXPECT_GT(shaft_counters.construction_steps, 0u);
}

// A volume query between two facing squares with nothing between them is
// decided visible without casting by the shaft backend (the squares are
// ignored by every segment), and with a wall across the shaft blocked; kd
// casts every segment. The same flags from kd, shaft and hlcts.
TEST(VisibilityOracles, VolumeQueriesDecidedWithoutRays) {
    const Quad floor{Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 0, 0)};    // +y
    const Quad ceiling{Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(0, 1, 1)};  // -y
    const Quad wall{Vec3(-1, 0.5f, -1), Vec3(-1, 0.5f, 2), Vec3(2, 0.5f, 2),
                    Vec3(2, 0.5f, -1)};
    for (const bool walled : {false, true}) {
        SCOPED_TRACE(walled ? "a wall between" : "nothing between");
        Geometry g;
        const std::uint32_t fp = g.add_polygon(floor), cp = g.add_polygon(ceiling);
        // Clutter on both sides of the shaft, so the tree has cells to walk.
        for (int i = 0; i < 8; ++i) {
            const float x = static_cast<float>(i < 4 ? i - 7 : i);
            g.add_triangle(Vec3(x, -1, -1), Vec3(x + 0.5f, -1, 2), Vec3(x, 2, 2));
        }
        if (walled) g.add_polygon(wall);
        const KdTree tree(g, KdBuildParams::standard());
        const Oracles o(tree);
        VolumeQuery q;
        for (const Vec3& v : floor) q.receiver_box.extend(v);
        for (const Vec3& v : ceiling) q.source_box.extend(v);
        std::mt19937 rng(5);
        std::uniform_real_distribution<float> u(0, 1);
        std::vector<Ray> segments;
        for (int i = 0; i < 64; ++i) {
            const Vec3 x = sample_convex_polygon(floor, u(rng), u(rng));
            const Vec3 y = sample_convex_polygon(ceiling, u(rng), u(rng));
            segments.push_back(Ray{x, y - x, 0.0f, 1.0f});
        }
        const std::vector<IgnorePrims> ignore(segments.size(), IgnorePrims(fp, cp));
        q.segments = segments;
        q.ignore = ignore;
        const std::vector<std::uint8_t> expected(segments.size(), walled ? 1 : 0);
        auto flags_of = [&](const VisibilityOracle& oracle, OracleCounters& c) {
            std::vector<std::uint8_t> flags(segments.size(), 2);
            oracle.query_volumes(q, flags, c);
            return flags;
        };
        OracleCounters kd, shaft, hlcts;
        EXPECT_EQ(flags_of(o.kd, kd), expected);
        EXPECT_EQ(flags_of(o.shaft_box, shaft), expected);
        EXPECT_EQ(flags_of(o.hlcts, hlcts), expected);
        EXPECT_EQ(kd.rays, 64u);
        EXPECT_EQ(shaft.links_without_rays, 1u);
        EXPECT_EQ(shaft.rays, 0u);
    }
}

}  // namespace
}  // namespace lcts
