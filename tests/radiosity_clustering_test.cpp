// Volume clustering: a furnace of many small polygons, a generated room with
// clustering against without, energy balance, thread-count and oracle
// independence, and scenes of no, one and only coplanar polygons.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "lcts/scene/error.h"
#include "lcts/scene/load.h"
#include "radiosity/clusters.h"
#include "radiosity/gathering.h"
#include "radiosity_test_util.h"
#include "scenes/room/room.h"
#include "temp_dir_test.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using test::SceneBuilder;

// A closed unit cube whose every face is an n × n grid of quads facing in,
// all of one material.
lcts::Scene tiled_cube(int n, const Vec3& rho, const Vec3& emission) {
    SceneBuilder b;
    const std::uint32_t m = b.material(rho, emission);
    const float s = 1.0f / static_cast<float>(n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const float u0 = i * s, u1 = (i + 1) * s, v0 = j * s, v1 = (j + 1) * s;
            for (float w : {0.0f, 1.0f}) {
                // Faces x = w, y = w, z = w; the far one reversed to face in.
                const bool far = w > 0.5f;
                auto quad = [&](Vec3 a, Vec3 c1, Vec3 c2, Vec3 d) {
                    if (far) std::swap(c1, d);
                    b.quad(a, c1, c2, d, m);
                };
                quad({w, u0, v0}, {w, u1, v0}, {w, u1, v1}, {w, u0, v1});
                quad({v0, w, u0}, {v0, w, u1}, {v1, w, u1}, {v1, w, u0});
                quad({u0, v0, w}, {u1, v0, w}, {u1, v1, w}, {u0, v1, w});
            }
        }
    return b.scene;
}

// Area-weighted mean radiosity (dominant channel) of each material's leaves.
std::map<std::uint32_t, double> material_means(const Solution& sol, int channel) {
    std::map<std::uint32_t, double> sum, area;
    for (std::uint32_t id : sol.leaves()) {
        const Element& e = sol.elements[id];
        const std::uint32_t m = sol.patches[e.patch].material;
        sum[m] += e.area * e.radiosity[channel];
        area[m] += e.area;
    }
    for (auto& [m, s] : sum) s /= area[m];
    return sum;
}

class Clustering : public lcts::test::TempDirTest {
  protected:
    lcts::Scene room(int boxes, std::uint32_t seed) const {
        const auto path = dir() / ("room" + std::to_string(boxes) + ".obj");
        lcts::scenes::write_room({boxes, seed}, path);
        return lcts::load_scene(path);
    }
};

SolverParams clustered(double eps) {
    SolverParams p;
    p.eps = eps;
    p.clustering = radiosity::Clustering::On;
    return p;
}

// Every surface emits E and reflects ρ in a closed box: B = E / (1 − ρ)
// everywhere. 6 × 10² tiles; clustering links them from one root link.
// Measured (eps 1e-4; patch radiosity against the exact value): area-weighted
// mean +0.25 %, RMS 1.6 %, worst patch 5.3 %, escaped −0.50 % of the emitted
// power, 138 k links (without clustering: +0.29 %, 0.39 %, 1.1 %, −0.58 %,
// 324 k links). A cluster pushes one irradiance to all its patches, so the
// patches spread more than under element links.
TEST_F(Clustering, FurnaceOfManySmallPolygonsIsUniform) {
    const float rho = 0.5f;
    const Vec3 e(1.0f, 2.0f, 0.5f);
    const lcts::Scene scene = tiled_cube(10, Vec3::Constant(rho), e);
    SolverParams p = clustered(1e-4);
    p.rays = 4;  // a convex room: nothing occludes
    const Solution sol = solve(scene, p);
    ASSERT_EQ(sol.patches.size(), 600u);
    EXPECT_EQ(sol.stats.clusters, 599u);
    EXPECT_GT(sol.stats.cluster_links, 0u);
    const Vec3 expect = e / (1.0f - rho);
    double sum = 0.0, sq = 0.0, area = 0.0, worst = 0.0;
    for (std::uint32_t i = 0; i < sol.patches.size(); ++i) {
        const double rel = sol.elements[i].radiosity[1] / expect[1] - 1.0;
        const double a = sol.patches[i].area;
        sum += a * rel;
        sq += a * rel * rel;
        area += a;
        worst = std::max(worst, std::abs(rel));
    }
    EXPECT_LT(std::abs(sum / area), 0.01);
    EXPECT_LT(std::sqrt(sq / area), 0.03);
    EXPECT_LT(worst, 0.10);
    EXPECT_LT(std::abs(sol.stats.escaped), 0.01 * sol.stats.emitted);
}

// A generated room (8 objects, 125 polygons) at eps 1e-3 with clustering and
// without: the area-weighted mean of every material's leaves (the light's
// colour channel) agrees within 2 % (measured: worst 0.82 %, a box).
TEST_F(Clustering, RoomAgreesWithTheUnclusteredSolution) {
    const lcts::Scene scene = room(8, 7);
    SolverParams off;
    off.eps = 1e-3;
    off.clustering = radiosity::Clustering::Off;
    const Solution a = solve(scene, off);
    const Solution b = solve(scene, clustered(1e-3));
    EXPECT_GT(b.stats.cluster_links, 0u);
    const auto ma = material_means(a, 1), mb = material_means(b, 1);
    ASSERT_EQ(ma.size(), mb.size());
    for (const auto& [m, mean] : ma) {
        ASSERT_GT(mean, 0.0) << "material " << m;
        EXPECT_NEAR(mb.at(m) / mean, 1.0, 0.02)
            << "material " << scene.materials[m].name << ": " << mb.at(m) << " against "
            << mean;
    }
}

// A closed room keeps its light: what is not absorbed has escaped, and
// little escapes (measured at eps 1e-3: escaped 1.5 %, without clustering
// 1.4 %; emitted − absorbed − escaped 1e-5 of the emitted power).
TEST_F(Clustering, ClosedRoomBalancesItsEnergy) {
    const lcts::Scene scene = room(8, 7);
    const Solution sol = solve(scene, clustered(1e-3));
    const SolveStats& st = sol.stats;
    EXPECT_NEAR(st.emitted - st.absorbed, st.escaped, 1e-4 * st.emitted);
    EXPECT_LT(std::abs(st.escaped), 0.03 * st.emitted);
    for (std::uint32_t i = 0; i < sol.patches.size(); ++i)
        EXPECT_GT(sol.elements[i].radiosity.maxCoeff(), 0.0f)
            << "patch " << i << " receives no light";
}

// Push–pull loses no power: after a further iteration of a clustered
// solution, the power its leaves receive (Σ A·H over leaves) is the power
// gathered over every link, by elements and clusters (Σ A·gathered), to float
// rounding, in every channel; and so after each of several iterations.
TEST_F(Clustering, PushPullKeepsThePowerEveryLinkDelivers) {
    const lcts::Scene scene = room(8, 7);
    Solution sol = solve(scene, clustered(1e-3));
    ASSERT_GT(sol.stats.cluster_links, 0u);
    const std::vector<std::uint32_t> leaves = sol.leaves();
    for (int iteration = 0; iteration < 3; ++iteration) {
        gather_and_push_pull(sol, 1e-6);
        lcts::Vec3d received = lcts::Vec3d::Zero(), delivered = lcts::Vec3d::Zero();
        for (std::uint32_t id : leaves)
            received +=
                sol.elements[id].area * sol.elements[id].irradiance.cast<double>();
        for (const Element& e : sol.elements)
            delivered += e.area * e.gathered.cast<double>();
        for (const Cluster& c : sol.clusters)
            delivered += c.area * c.gathered.cast<double>();
        for (int c = 0; c < 3; ++c) {
            ASSERT_GT(delivered[c], 0.0);
            EXPECT_NEAR(received[c] / delivered[c], 1.0, 1e-5)
                << "iteration " << iteration << ", channel " << c;
        }
    }
}

// Every kd-based oracle answers the cluster links' segments alike, so the
// clustered solutions are bit-identical; so are those on one and two threads.
TEST_F(Clustering, OraclesAndThreadCountsGiveTheSameSolution) {
    const lcts::Scene scene = room(4, 3);
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    SolverParams p = clustered(1e-3);
    p.threads = 1;
    const Solution reference = solve(scene, p, &tree);
    ASSERT_GT(reference.stats.cluster_links, 0u);
    auto same = [&](const Solution& s, const char* what) {
        ASSERT_EQ(s.elements.size(), reference.elements.size()) << what;
        EXPECT_EQ(s.stats.links, reference.stats.links) << what;
        for (std::size_t i = 0; i < s.elements.size(); ++i)
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(s.elements[i].radiosity[c], reference.elements[i].radiosity[c])
                    << what << ": element " << i;
    };
    p.threads = 2;
    const Solution two = solve(scene, p, &tree);
    same(two, "two threads");
    EXPECT_EQ(two.stats.visibility.rays, reference.stats.visibility.rays);
    for (lcts::VisibilityMethod m :
         {lcts::VisibilityMethod::Rope, lcts::VisibilityMethod::Shaft,
          lcts::VisibilityMethod::Hlcts}) {
        p.visibility = m;
        same(solve(scene, p, &tree), std::string(lcts::method_name(m)).c_str());
    }
}

TEST_F(Clustering, ScenesOfNoOneOrOnlyCoplanarPolygons) {
    // No polygons: refused as without clustering.
    SceneBuilder none;
    EXPECT_THROW(solve(none.scene, clustered(1e-4)), lcts::InputError);

    // One polygon: no cluster, no link, B = E.
    SceneBuilder one;
    const std::uint32_t lit = one.material(Vec3::Constant(0.5f), Vec3(1.0f, 2.0f, 3.0f));
    one.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, lit);
    const Solution single = solve(one.scene, clustered(1e-4));
    EXPECT_EQ(single.stats.clusters, 0u);
    EXPECT_EQ(single.stats.links, 0u);
    EXPECT_EQ(single.elements[0].radiosity, Vec3(1.0f, 2.0f, 3.0f));

    // A plane of tiles facing one way, one of them lit: a planar root
    // cluster, nothing exchanged, every tile keeps its emission as without
    // clustering.
    SceneBuilder flat;
    const std::uint32_t dark = flat.material(Vec3::Constant(0.5f), Vec3::Zero());
    const std::uint32_t light = flat.material(Vec3::Constant(0.5f), Vec3::Ones());
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 5; ++j)
            flat.quad({float(i), float(j), 0}, {float(i + 1), float(j), 0},
                      {float(i + 1), float(j + 1), 0}, {float(i), float(j + 1), 0},
                      i == 2 && j == 2 ? light : dark);
    const Solution plane = solve(flat.scene, clustered(1e-4));
    EXPECT_EQ(plane.stats.clusters, 29u);
    EXPECT_TRUE(plane.clusters[0].planar);
    EXPECT_EQ(plane.stats.links, 0u);
    for (std::uint32_t id : plane.leaves())
        EXPECT_EQ(plane.elements[id].radiosity,
                  plane.patches[plane.elements[id].patch].emission);
}

// By default the solver clusters from kClusteringFromPatches patches on: a
// tiled box of 6 × 13² = 1014 tiles clusters, one of 6 × 12² = 864 does not.
TEST_F(Clustering, AutoClustersFromAThousandPatches) {
    ASSERT_EQ(radiosity::kClusteringFromPatches, 1000u);
    SolverParams p;
    p.eps = 1e-2;
    p.rays = 1;
    ASSERT_EQ(p.clustering, radiosity::Clustering::Auto);
    const Solution big = solve(tiled_cube(13, Vec3::Constant(0.5f), Vec3::Ones()), p);
    EXPECT_TRUE(big.stats.clustered);
    EXPECT_EQ(big.stats.clusters, 1013u);
    const Solution small = solve(tiled_cube(12, Vec3::Constant(0.5f), Vec3::Ones()), p);
    EXPECT_FALSE(small.stats.clustered);
    EXPECT_EQ(small.stats.clusters, 0u);
    EXPECT_EQ(small.stats.cluster_links, 0u);
}

// The hierarchy: every cluster's area, box and patch range agree with its
// children's, and every patch is in exactly one leaf position.
TEST_F(Clustering, HierarchyHoldsEveryPatchOnce) {
    const lcts::Scene scene = room(8, 7);
    Solution sol;
    sol.patches = make_patches(scene);
    build_clusters(sol, 1e-6);
    ASSERT_EQ(sol.clusters.size(), sol.patches.size() - 1);
    std::vector<int> seen(sol.patches.size(), 0);
    for (std::size_t c = 0; c < sol.clusters.size(); ++c) {
        const Cluster& k = sol.clusters[c];
        double area = 0.0;
        std::uint32_t count = 0;
        lcts::Aabb box;
        for (NodeId child : k.children) {
            if (is_cluster(child)) {
                const Cluster& d = sol.clusters[node_index(child)];
                EXPECT_EQ(d.parent, static_cast<std::int32_t>(c));
                EXPECT_GT(node_index(child), c);
                count += d.count;
            } else {
                ++seen[child];
                EXPECT_EQ(sol.patch_cluster[child], static_cast<std::int32_t>(c));
                ++count;
            }
            area += node_area(sol, child);
            box.extend(node_box(sol, child));
        }
        EXPECT_EQ(count, k.count);
        EXPECT_NEAR(area, k.area, 1e-9 * k.area);
        EXPECT_EQ(box.lo, k.box.lo);
        EXPECT_EQ(box.hi, k.box.hi);
    }
    for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], 1) << "patch " << i;
}

}  // namespace
}  // namespace radiosity
