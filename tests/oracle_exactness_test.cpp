// Every kd-based visibility oracle (kd, rope, shaft with box and polygon
// shafts, hlcts) gives exactly the kd oracle's answer: per segment (one-sample
// queries) and per link, for top-level links and for refined links that start
// from their parent's state. Where a scene is small enough, every answer is
// also checked against brute force: the same segments tested against every
// primitive.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <random>

#include "lcts/kdtree/kdtree.h"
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

// The link's visibility with every segment tested against every primitive but
// the link's own two, weighed as the oracles weigh it.
float brute_force_visibility(const Geometry& g, const VisibilityQuery& q) {
    const LinkSamples s = link_samples(q);
    const std::vector<Ray> segments(s.segments.begin(), s.segments.end());
    const std::vector<double> weight(s.weight.begin(), s.weight.end());
    std::vector<std::uint8_t> blocked(segments.size(), 0);
    for (std::size_t i = 0; i < segments.size(); ++i)
        for (std::uint32_t p = 0; p < g.size() && !blocked[i]; ++p) {
            float t = 0.0f;
            if (p != q.receiver.prim && p != q.source.prim &&
                g.intersect(p, segments[i], t))
                blocked[i] = 1;
        }
    return weighted_visibility(weight, blocked);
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
          hlcts_plain(tree, LctsFlags{false, false, false}) {}
    const Geometry* brute;
    KdOracle kd;
    KdOracle rope;
    ShaftOracle shaft_box, shaft_poly;
    HlctsOracle hlcts, hlcts_plain;  // with and without the §4.3 improvements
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
    const VisibilityAnswer hl = o.hlcts.query(q, c);
    const VisibilityAnswer hl_plain = o.hlcts_plain.query(q, c);
    EXPECT_EQ(hl.visibility, expected) << "hlcts, seed " << seed;
    EXPECT_EQ(hl_plain.visibility, expected)
        << "hlcts without improvements, seed " << seed;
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

// Random quads of the scene's quad primitives, random sub-rectangles of each;
// with `brute`, every kd answer also against brute force; with `facing_only`,
// only pairs that face each other (the links the solver makes). Returns what
// the links covered.
Compared check_scene_links(const Geometry& g, const KdTree& tree, unsigned seed,
                           int links, int samples, bool brute = false,
                           bool facing_only = false) {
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
            // Whole patch a third of the time (touching its neighbours),
            // otherwise a random sub-element.
            if (rng() % 3 == 0) return sub_quad(g.polygon_vertices(p), 0, 1, 0, 1);
            const float u0 = 0.9f * u(rng), v0 = 0.9f * u(rng);
            return sub_quad(g.polygon_vertices(p), u0,
                            u0 + 0.1f * (1 + u(rng)) * (1 - u0), v0,
                            v0 + 0.1f * (1 + u(rng)) * (1 - v0));
        };
        const Quad ea = element(a), eb = element(b);
        if (facing_only && !polygons_face_each_other(ea, eb)) {
            --pairs;
            continue;
        }
        check_link(o, ea, a, eb, b, seed * 100003ull + i, samples, compared);
    }
    // Each link: itself, 4 children and 16 grandchildren, all compared.
    EXPECT_GT(pairs, facing_only ? links / 5 : links * 9 / 10);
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

// The four children of a receiver split trace each new boundary segment once:
// the five new corners (four edge midpoints and the centre) to the source's
// four corners, 20 segments instead of 4 × 12; the parent's own 16 segments are
// reused (§4.2.3 case 2). Answers stay the kd oracle's.
TEST(VisibilityOracles, SiblingsTraceSharedBoundarySegmentsOnce) {
    const Scene scene = load_scene(test::source_dir() / "scenes" / "cornell-box.obj");
    const KdTree tree(scene.geometry, KdBuildParams::standard());
    std::vector<std::uint32_t> quads;
    for (std::uint32_t p = 0; p < scene.geometry.size(); ++p)
        if (scene.geometry.type(p) == PrimType::Polygon &&
            scene.geometry.polygon(p).count == 4)
            quads.push_back(p);
    ASSERT_GE(quads.size(), 2u);
    const KdOracle kd(tree);
    const HlctsOracle hlcts(tree);
    const auto r = scene.geometry.polygon_vertices(quads[0]);
    const auto s = scene.geometry.polygon_vertices(quads[1]);
    VisibilityQuery q;
    q.receiver = {r, quads[0]};
    q.source = {s, quads[1]};
    q.samples = 16;
    OracleCounters parent_counters;
    const VisibilityAnswer parent = hlcts.query(q, parent_counters);
    EXPECT_EQ(parent_counters.boundary_rays, 16u);
    OracleCounters children;
    for (int child = 0; child < 4; ++child) {
        const Quad rc = quadrant(r, child);
        VisibilityQuery cq = q;
        cq.receiver = {rc, quads[0]};
        cq.seed = static_cast<std::uint64_t>(child) + 1;
        OracleCounters c;
        const float expected = kd.query(cq, c).visibility;
        cq.parent = parent.state.get();
        EXPECT_EQ(hlcts.query(cq, children).visibility, expected) << "child " << child;
    }
    EXPECT_EQ(children.boundary_rays, 20u);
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
// Pairs that face each other only: between coplanar faces of a shelf (a
// board's underside and a box top in the same plane, y = 1.95) kd and rope
// miss, by a rounding of the segment's height, the edge of a board end that
// brute force, shaft and hlcts hit (see the disabled traversal test
// Traverse.DISABLED_SegmentInASplitPlaneMeetsAnEdge); the solver never links
// such pairs.
TEST(VisibilityOracles, RoomsOverSeedsAgainstBruteForce) {
    for (std::uint32_t seed : {1u, 2u, 3u, 4u}) {
        SCOPED_TRACE("room seed " + std::to_string(seed));
        const auto path = std::filesystem::temp_directory_path() /
                          ("lcts_oracles_room_" + std::to_string(seed) + ".obj");
        scenes::write_room({8, seed}, path);
        const Scene scene = load_scene(path);
        const KdTree tree(scene.geometry, KdBuildParams::standard());
        check_scene_links(scene.geometry, tree, 10 + seed, 200, 1, true, true);
        expect_every_kind(
            check_scene_links(scene.geometry, tree, 20 + seed, 80, 16, true, true),
            "small room");
    }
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

}  // namespace
}  // namespace lcts
