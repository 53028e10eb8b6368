// Hierarchical (TA_B^rec) and rope traversal against brute force: identical
// closest hit (same primitive, bit-equal t) and identical any-hit answers on
// random soups and degenerate scenes, for both kd-tree presets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "lcts/scene/load.h"
#include "scenes/room/room.h"
#include "traverse_scenes.h"

namespace lcts {
namespace {

using test::Rng;
using test::uniform;
using test::uniform_vec;

// Where the degenerate rays aim: the scene box and a coarse grid of shared
// coordinates (split planes are likely to lie on it).
struct RayRecipe {
    Aabb box;
    int steps = 8;
};

float grid_coord(Rng& rng, const RayRecipe& r, int axis) {
    const int i = std::uniform_int_distribution<int>(0, r.steps)(rng);
    return r.box.lo[axis] +
           (r.box.hi[axis] - r.box.lo[axis]) * static_cast<float>(i) / r.steps;
}
Vec3 grid_point(Rng& rng, const RayRecipe& r) {
    return {grid_coord(rng, r, 0), grid_coord(rng, r, 1), grid_coord(rng, r, 2)};
}

// A vertex of a random primitive (triangles and polygons), or a random point.
Vec3 some_vertex(Rng& rng, const Geometry& g, const RayRecipe& r) {
    const auto p = std::uniform_int_distribution<std::uint32_t>(0, g.size() - 1)(rng);
    switch (g.type(p)) {
        case PrimType::Triangle: {
            const Triangle& t = g.triangle(p);
            const int k = std::uniform_int_distribution<int>(0, 2)(rng);
            return k == 0 ? t.v0 : k == 1 ? Vec3(t.v0 + t.e1) : Vec3(t.v0 + t.e2);
        }
        case PrimType::Polygon:
        case PrimType::Patch: {
            const auto v = g.polygon_vertices(p);
            return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
        }
        default:
            return uniform_vec(rng, r.box.lo, r.box.hi);
    }
}

Vec3 axis_dir(Rng& rng) {
    Vec3 d = Vec3::Zero();
    d[std::uniform_int_distribution<int>(0, 2)(rng)] =
        std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0f : -1.0f;
    return d;
}

// One ray of a random kind (ordinary, segment, axis-parallel, in a grid plane,
// through a vertex, starting on a surface, zero-length, very long, along grid
// lines, through grid points).
Ray make_ray(Rng& rng, const Geometry& g, const RayRecipe& r) {
    const Vec3 ext = r.box.extent();
    const Vec3 lo = r.box.lo - 0.2f * ext, hi = r.box.hi + 0.2f * ext;
    Ray ray;
    ray.org = uniform_vec(rng, lo, hi);
    ray.dir = test::random_dir(rng);
    ray.tmin = 0.0f;
    ray.tmax = kInfinity;
    const int kind = std::uniform_int_distribution<int>(0, 11)(rng);
    switch (kind) {
        case 0:
            break;
        case 1: {  // segment between two points
            ray.dir = uniform_vec(rng, lo, hi) - ray.org;
            ray.tmax = 1.0f;
            break;
        }
        case 2:  // axis-parallel
            ray.dir = axis_dir(rng);
            break;
        case 3: {  // in a grid plane
            const int k = std::uniform_int_distribution<int>(0, 2)(rng);
            ray.org[k] = grid_coord(rng, r, k);
            ray.dir[k] = 0.0f;
            break;
        }
        case 4: {  // through a vertex
            const Vec3 v = some_vertex(rng, g, r);
            ray.dir = v - ray.org;
            ray.tmax = std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0f : kInfinity;
            break;
        }
        case 5: {  // starting on a surface
            TraversalCounters c;
            const Hit h = closest_hit_brute(g, ray, c);
            if (h.valid()) {
                ray.org = ray.at(h.t);
                const int m = std::uniform_int_distribution<int>(0, 2)(rng);
                ray.dir = m == 0   ? test::random_dir(rng)
                          : m == 1 ? Vec3(-ray.dir)
                                   : axis_dir(rng);
            }
            break;
        }
        case 6: {  // zero-length segment, sometimes exactly at a hit
            TraversalCounters c;
            const Hit h = closest_hit_brute(g, ray, c);
            const float t = h.valid() && (rng() & 1) ? h.t : uniform(rng, 0.0f, 20.0f);
            ray.tmin = ray.tmax = t;
            break;
        }
        case 7: {  // very long: far origin or tiny direction
            if (rng() & 1) {
                ray.org = r.box.center() - 1e4f * ext.norm() * ray.dir;
            } else {
                ray.dir *= 1e-3f;
                ray.tmax = 1e30f;
            }
            break;
        }
        case 8: {  // along a grid line (in two grid planes at once)
            ray.org = grid_point(rng, r);
            ray.dir = axis_dir(rng);
            const int k =
                ray.dir.cwiseAbs().maxCoeff() == std::abs(ray.dir.x()) && ray.dir.x() != 0
                    ? 0
                    : (ray.dir.y() != 0 ? 1 : 2);
            ray.org[k] = uniform(rng, lo[k], hi[k]);
            break;
        }
        case 9: {  // from a grid point through another grid point
            ray.org = grid_point(rng, r);
            ray.dir = grid_point(rng, r) - ray.org;
            if (ray.dir.squaredNorm() == 0.0f) ray.dir = Vec3(1, 1, 1);
            break;
        }
        case 10: {  // grid-point origin, diagonal direction
            ray.org = grid_point(rng, r);
            ray.dir = Vec3((rng() & 1) ? 1.f : -1.f, (rng() & 1) ? 1.f : -1.f,
                           (rng() & 1) ? 1.f : 0.f);
            break;
        }
        case 11: {  // through a vertex, starting at another vertex
            ray.org = some_vertex(rng, g, r);
            ray.dir = some_vertex(rng, g, r) - ray.org;
            if (ray.dir.squaredNorm() == 0.0f) ray.dir = test::random_dir(rng);
            ray.tmax = (rng() & 1) ? 1.0f : kInfinity;
            break;
        }
    }
    return ray;
}

// LCTS_TRAVERSE_SEED=<n> in the environment shifts every seed (for sweeps).
std::uint32_t seed_shift() {
    const char* s = std::getenv("LCTS_TRAVERSE_SEED");
    return s ? static_cast<std::uint32_t>(std::strtoul(s, nullptr, 10)) : 0u;
}

void cross_check(const Geometry& g, std::uint32_t seed, int rays, const char* scene,
                 int steps = 8) {
    for (KdPreset preset : {KdPreset::Paper, KdPreset::Default}) {
        const KdTree tree(g, params_for(preset));
        RayRecipe recipe{tree.bounds(), steps};
        Rng rng(seed);
        int failures = 0;
        TraversalCounters total;
        for (int i = 0; i < rays && failures < 10; ++i) {
            const Ray ray = make_ray(rng, g, recipe);
            IgnorePrims ignore;
            if (i % 4 == 0) {
                TraversalCounters c;
                const std::uint32_t hit = closest_hit_brute(g, ray, c).prim;
                ignore = {hit,
                          std::uniform_int_distribution<std::uint32_t>(0, g.size() - 1)(rng)};
            }
            const std::string err = test::check_ray(tree, ray, ignore);
            if (!err.empty()) {
                ++failures;
                ADD_FAILURE() << scene << " preset "
                              << (preset == KdPreset::Paper ? "paper" : "default")
                              << " seed " << seed << " ray " << i << ":" << err;
            }
            closest_hit(tree, ray, total);
        }
        EXPECT_EQ(total.rays, static_cast<std::uint64_t>(rays));
        EXPECT_GE(total.steps, total.leaves);
        EXPECT_EQ(total.steps, total.interior_steps + total.leaves);
        EXPECT_GE(total.leaves, total.empty_leaves);
    }
}

TEST(Traverse, RandomSoup) {
    const std::uint32_t seed = 1234 + seed_shift();
    cross_check(test::random_soup(seed, 800), seed, test::ray_budget(100000), "soup");
}

TEST(Traverse, RandomSoupSecondSeed) {
    const std::uint32_t seed = 98765 + seed_shift();
    cross_check(test::random_soup(seed, 300), seed, test::ray_budget(100000), "soup2");
}

TEST(Traverse, AxisAlignedQuads) {
    const std::uint32_t seed = 77 + seed_shift();
    cross_check(test::axis_quads(seed, 200), seed, test::ray_budget(100000),
                "axis_quads");
}

TEST(Traverse, CoplanarQuads) {
    const std::uint32_t seed = 4242 + seed_shift();
    cross_check(test::coplanar_quads(seed), seed, test::ray_budget(100000), "coplanar",
                12);
}

TEST(Traverse, CubeGrid) {
    const std::uint32_t seed = 5 + seed_shift();
    cross_check(test::cube_grid(seed, 5), seed, test::ray_budget(100000), "cube_grid", 5);
}

TEST(Traverse, SingleAndEmptyScenes) {
    Geometry empty;
    const KdTree t0(empty, KdBuildParams::standard());
    TraversalCounters c;
    const Ray ray{{0, 0, 0}, {1, 0, 0}, 0, kInfinity};
    EXPECT_FALSE(closest_hit(t0, ray, c).valid());
    EXPECT_FALSE(closest_hit_rope(t0, ray, c).valid());
    EXPECT_FALSE(any_hit(t0, ray, c));
    EXPECT_FALSE(any_hit_rope(t0, ray, c));

    Geometry one;
    test::add_axis_quad(one, 0, 1.0f, 0, 1, 0, 1);
    const KdTree t1(one, KdBuildParams::standard());
    const Ray hit{{0, 0.5f, 0.5f}, {1, 0, 0}, 0, kInfinity};
    EXPECT_EQ(closest_hit(t1, hit, c).prim, 0u);
    EXPECT_EQ(closest_hit(t1, hit, c).t, 1.0f);
    EXPECT_TRUE(test::check_ray(t1, hit).empty());
    // The quad's plane itself, and a zero-length segment on it
    EXPECT_TRUE(test::check_ray(t1, Ray{{1, 0.5f, -1}, {0, 0, 1}, 0, kInfinity}).empty());
    EXPECT_TRUE(test::check_ray(t1, Ray{{0, 0.5f, 0.5f}, {1, 0, 0}, 1, 1}).empty());
}

TEST(Traverse, HitExactlyOnSplitPlaneTiesBySmallestId) {
    // Two coincident quads: equal t, the smaller id wins.
    Geometry g;
    for (int i = 0; i < 30; ++i)
        test::add_axis_quad(g, 2, static_cast<float>(i % 10), 0, 4, 0, 4);
    const KdTree tree(g, KdBuildParams::standard());
    TraversalCounters c;
    const Ray ray{{1, 1, -1}, {0, 0, 1}, 0, kInfinity};
    const Hit h = closest_hit(tree, ray, c);
    EXPECT_EQ(h.prim, 0u);
    EXPECT_EQ(h.t, 1.0f);
    EXPECT_EQ(closest_hit_rope(tree, ray, c).prim, 0u);
    // From above: quad 9 (z = 9) is nearest, coincident copies 19 and 29
    const Ray down{{1, 1, 20}, {0, 0, -1}, 0, kInfinity};
    EXPECT_EQ(closest_hit(tree, down, c).prim, 9u);
    EXPECT_EQ(closest_hit_rope(tree, down, c).prim, 9u);
}

// A segment that lies in a split plane within a rounding of its height
// (y = 1.95, the underside of a shelf's top board and a box top beside it)
// meets the edge of the board's end face (primitive 101) at t = 0.192. The
// traversals once gave the child above the plane a zero-length interval and
// missed it; both children must get the stretch within eps of the plane.
// Found by the brute-force oracle test on rooms.
TEST(Traverse, SegmentInASplitPlaneMeetsAnEdge) {
    const auto path = std::filesystem::temp_directory_path() / "lcts_traverse_room.obj";
    scenes::write_room({8, 4}, path);
    const Scene scene = load_scene(path);
    const KdTree tree(scene.geometry, KdBuildParams::standard());
    const Ray ray{{1.49952805f, 1.95000005f, 3.09718275f},
                  {0.8444134f, -1.1920929e-07f, 0.637375593f},
                  0.0f,
                  1.0f};
    const IgnorePrims ignore(104, 55);  // the link's own two faces
    TraversalCounters c;
    ASSERT_TRUE(any_hit_brute(scene.geometry, ray, c, ignore));
    EXPECT_TRUE(any_hit(tree, ray, c, ignore));
    EXPECT_TRUE(any_hit_rope(tree, ray, c, ignore));
}

}  // namespace
}  // namespace lcts
