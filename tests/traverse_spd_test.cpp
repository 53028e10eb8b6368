// Hierarchical and rope traversal against brute force on the eight SPD scenes
// (both kd-tree presets): camera rays, random segments and rays leaving
// surfaces. Skipped when the reference scenes (../shared) are absent.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "lcts/scene/load.h"
#include "test_util.h"
#include "traverse_scenes.h"

namespace lcts {
namespace {

class SpdTraverse : public ::testing::TestWithParam<const char*> {};

TEST_P(SpdTraverse, MatchesBruteForce) {
    LCTS_REQUIRE_SHARED();
    const std::string name = GetParam();
    const Scene scene = load_scene(test::shared_dir() / "data" / "spd" / (name + ".nff"));
    const Geometry& g = scene.geometry;
    const KdTree paper(g, KdBuildParams::paper());
    const KdTree standard(g, KdBuildParams::standard());
    const Aabb box = standard.bounds();
    const std::uint32_t seed = 2024;
    test::Rng rng(seed);
    const int rays = test::ray_budget(1500);
    int failures = 0;
    for (int i = 0; i < rays && failures < 10; ++i) {
        Ray ray;
        const int kind = i % 3;
        if (kind == 0 && scene.camera) {
            const int res = 1024;
            ray = scene.camera->primary_ray(static_cast<int>(rng() % res),
                                            static_cast<int>(rng() % res), res);
        } else {
            ray.org = test::uniform_vec(rng, box.lo, box.hi);
            ray.dir = test::uniform_vec(rng, box.lo, box.hi) - ray.org;
            ray.tmin = 0.0f;
            ray.tmax = (rng() & 1) ? 1.0f : kInfinity;
            if (kind == 2) {
                // Leave a surface: start at a hit point, go back or elsewhere
                TraversalCounters c;
                const Hit h = closest_hit(standard, ray, c);
                if (h.valid()) {
                    ray.org = ray.at(h.t);
                    ray.dir = (rng() & 1) ? Vec3(-ray.dir) : test::random_dir(rng);
                    ray.tmax = kInfinity;
                }
            }
        }
        IgnorePrims ignore;
        if (i % 5 == 0) ignore = {static_cast<std::uint32_t>(rng() % g.size()), kNoPrimitive};
        for (const KdTree* tree : {&paper, &standard}) {
            const std::string err = test::check_ray(*tree, ray, ignore);
            if (!err.empty()) {
                ++failures;
                ADD_FAILURE() << name << (tree == &paper ? " paper" : " default")
                              << " seed " << seed << " ray " << i << ":" << err;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, SpdTraverse,
                         ::testing::Values("balls", "gears", "lattice", "mount", "rings",
                                           "teapot", "tetra", "tree"));

}  // namespace
}  // namespace lcts
