// The display mesh of a solution: no brightness jump where neighbouring
// patches of one flat surface meet (the Cornell ceiling around its light, and
// patches whose subdivisions do not nest), nothing blended across materials.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "lcts/scene/load.h"
#include "radiosity/exposure.h"
#include "radiosity/leaf_mesh.h"
#include "radiosity_test_util.h"

namespace radiosity {
namespace {

using lcts::Vec3;

double lum(const Vec3& v) {
    return luminance(v.x(), v.y(), v.z());
}

// The display value (vertex radiosity along the leaf's edge, as Gouraud
// shading and the picture interpolate it) at x on the edge of cell c that
// passes within `tol` of x; false when no edge of c does.
bool edge_value(const Solution& sol, const LeafMesh& mesh, std::size_t c, const Vec3& x,
                double tol, double& out) {
    const Element& e = sol.elements[mesh.leaves[c]];
    for (int k = 0; k < e.count; ++k) {
        const int k1 = (k + 1) % e.count;
        const Vec3 a = e.v[k], d = e.v[k1] - e.v[k];
        const double t = (x - a).dot(d) / d.squaredNorm();
        if (t < 0.0 || t > 1.0 || (a + static_cast<float>(t) * d - x).norm() > tol)
            continue;
        const Vec3& va = mesh.point_radiosity[mesh.cells[c][k]];
        const Vec3& vb = mesh.point_radiosity[mesh.cells[c][k1]];
        out = lum((1.0f - static_cast<float>(t)) * va + static_cast<float>(t) * vb);
        return true;
    }
    return false;
}

struct Jumps {
    std::vector<double> relative;  ///< |L_a − L_b| / mean, one per border sample
    double median() const {
        std::vector<double> s = relative;
        std::sort(s.begin(), s.end());
        return s.empty() ? 0.0 : s[s.size() / 2];
    }
    double max() const {
        return relative.empty() ? 0.0
                                : *std::max_element(relative.begin(), relative.end());
    }
};

// The brightness jumps across the borders between patches for which
// `in_surface` holds: at a quarter, half and three quarters of every leaf
// edge that another such patch's leaf also has an edge through, the display
// value seen from both leaves (brute force over the leaves).
Jumps border_jumps(const Solution& sol, const LeafMesh& mesh,
                   const std::function<bool(std::uint32_t)>& in_surface, double tol) {
    std::vector<std::size_t> cells;
    for (std::size_t c = 0; c < mesh.leaves.size(); ++c)
        if (in_surface(sol.elements[mesh.leaves[c]].patch)) cells.push_back(c);
    Jumps j;
    for (std::size_t c : cells) {
        const Element& e = sol.elements[mesh.leaves[c]];
        for (int k = 0; k < e.count; ++k) {
            const Vec3 a = e.v[k], b = e.v[(k + 1) % e.count];
            for (float t : {0.25f, 0.5f, 0.75f}) {
                const Vec3 x = a + t * (b - a);
                double mine = 0.0;
                if (!edge_value(sol, mesh, c, x, tol, mine)) continue;
                for (std::size_t d : cells) {
                    if (sol.elements[mesh.leaves[d]].patch == e.patch) continue;
                    double theirs = 0.0;
                    if (!edge_value(sol, mesh, d, x, tol, theirs)) continue;
                    const double mean = 0.5 * (mine + theirs);
                    j.relative.push_back(mean > 0.0 ? std::abs(mine - theirs) / mean
                                                    : 0.0);
                    break;
                }
            }
        }
    }
    return j;
}

TEST(LeafMesh, CornellCeilingHasNoSeamsAtTheDefaults) {
    const lcts::Scene scene =
        lcts::load_scene(std::string(LCTS_SOURCE_DIR) + "/scenes/cornell-box.obj");
    const Solution sol = solve(scene, SolverParams{});
    const LeafMesh mesh = build_leaf_mesh(sol);
    auto ceiling = [&](std::uint32_t patch) {
        const std::uint32_t g = scene.prim_group[sol.patches[patch].prim];
        return g != lcts::kNoName && scene.group_names[g] == "ceiling";
    };
    const Jumps j = border_jumps(sol, mesh, ceiling, 0.01);
    std::printf("ceiling: %zu border samples, jump median %.4f %%, max %.4f %%\n",
                j.relative.size(), 100 * j.median(), 100 * j.max());
    ASSERT_GT(j.relative.size(), 50u);  // the 8 ceiling patches' borders are found
    EXPECT_LE(j.median(), 0.01);
    EXPECT_LE(j.max(), 0.01);
}

TEST(LeafMesh, PatchesWhoseSubdivisionsDoNotNestMeetWithoutASeam) {
    // A floor of three coplanar quads: A = [0,1]², B1 = [1,2]×[0,0.37] and
    // B2 = [1,2]×[0.37,1], so B's corner (1, 0.37) lies inside A's right edge
    // and no subdivision of A has a corner there; a light above one side.
    test::SceneBuilder sb;
    const auto white = sb.material(Vec3::Constant(0.6f), Vec3::Zero());
    const auto light = sb.material(Vec3::Constant(0.5f), Vec3::Constant(10.0f));
    const float s = 0.37f;
    sb.quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, white);
    sb.quad({1, 0, 0}, {2, 0, 0}, {2, s, 0}, {1, s, 0}, white);
    sb.quad({1, s, 0}, {2, s, 0}, {2, 1, 0}, {1, 1, 0}, white);
    sb.quad({0.2f, 0.2f, 0.8f}, {0.2f, 0.5f, 0.8f}, {0.5f, 0.5f, 0.8f},
            {0.5f, 0.2f, 0.8f}, light);
    SolverParams p;
    p.eps = 1e-4;
    p.min_area = 1e-3;
    const Solution sol = solve(sb.scene, p);
    const LeafMesh mesh = build_leaf_mesh(sol);
    const Jumps j = border_jumps(
        sol, mesh, [](std::uint32_t patch) { return patch < 3; }, 1e-5);
    std::printf("floor: %zu border samples, jump median %.5f %%, max %.5f %%\n",
                j.relative.size(), 100 * j.median(), 100 * j.max());
    ASSERT_GT(j.relative.size(), 10u);
    EXPECT_LE(j.max(), 1e-3);
}

TEST(LeafMesh, NothingIsBlendedAcrossMaterialsAndCellsAreTheLeaves) {
    const lcts::Scene scene =
        lcts::load_scene(std::string(LCTS_SOURCE_DIR) + "/scenes/cornell-box.obj");
    SolverParams p;
    p.eps = 1e-3;
    const Solution sol = solve(scene, p);
    const LeafMesh mesh = build_leaf_mesh(sol);
    // The light's vertices stay at light values, although the light's border
    // touches the ceiling's
    double light_min = INFINITY;
    for (std::uint32_t id : mesh.leaves)
        if (sol.patches[sol.elements[id].patch].emission.maxCoeff() > 0.0f)
            light_min = std::min(light_min, lum(sol.elements[id].radiosity));
    for (std::size_t c = 0; c < mesh.leaves.size(); ++c) {
        const Element& e = sol.elements[mesh.leaves[c]];
        for (int k = 0; k < e.count; ++k) {
            const double v = lum(mesh.point_radiosity[mesh.cells[c][k]]);
            if (sol.patches[e.patch].emission.maxCoeff() > 0.0f)
                EXPECT_GE(v, 0.999 * light_min) << "cell " << c;
            else
                EXPECT_LT(v, 0.5 * light_min) << "cell " << c;
        }
    }
    // Every cell is its leaf, corner by corner
    ASSERT_EQ(mesh.cells.size(), sol.stats.leaves);
    for (std::size_t c = 0; c < mesh.leaves.size(); ++c) {
        const Element& e = sol.elements[mesh.leaves[c]];
        ASSERT_EQ(mesh.cell_of_element[mesh.leaves[c]], static_cast<std::int32_t>(c));
        for (int k = 0; k < e.count; ++k)
            EXPECT_LT((mesh.points[mesh.cells[c][k]] - e.v[k]).norm(), 0.01f) << c;
    }
}

}  // namespace
}  // namespace radiosity
