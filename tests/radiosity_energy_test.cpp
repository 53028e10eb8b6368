// Energy against physics, not against its own definitions: the solver's
// absorbed and escaped power compared with closed forms for an open scene,
// and a closed scene with a floating occluder that must keep its light.
#include <cmath>

#include <gtest/gtest.h>

#include "radiosity/solver.h"
#include "radiosity_test_util.h"

namespace radiosity {
namespace {

using lcts::Vec3;
using test::SceneBuilder;

// Two black, directly opposed unit squares one apart, the lower one emitting
// E: the upper one absorbs E·A·F12 and the rest, E·A·(1 − F12), leaves the
// scene (F12 of REFERENCES §5). Nothing reflects, so both figures are exact.
TEST(Energy, OpenScenePowerMatchesTheClosedForm) {
    SceneBuilder sb;
    const Vec3 e(1.0f, 2.0f, 0.5f);
    const auto lamp = sb.material(Vec3::Zero(), e);
    const auto black = sb.material(Vec3::Zero(), Vec3::Zero());
    sb.quad({0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}, lamp);   // faces +y
    sb.quad({0, 1, 0}, {1, 1, 0}, {1, 1, 1}, {0, 1, 1}, black);  // faces −y
    SolverParams p;
    p.eps = 1e-5;
    p.min_area = 1e-4;
    const Solution sol = solve(sb.scene, p);
    const SolveStats& st = sol.stats;
    const double f12 = test::ff_parallel(1.0, 1.0);
    const double emitted = e.cast<double>().mean();
    EXPECT_NEAR(st.emitted, emitted, 1e-6 * emitted);
    EXPECT_NEAR(st.absorbed, emitted * f12, 2e-3 * emitted * f12);
    EXPECT_NEAR(st.escaped, emitted * (1.0 - f12), 2e-3 * emitted * (1.0 - f12));
}

// A closed box with a floating box inside (touching nothing): all emitted
// power is absorbed. The bound is what the solver keeps today; removing the
// remaining loss (area-averaged transport, the form-factor estimate) is the
// solver's own work and tightens it.
TEST(Energy, ClosedBoxWithAFloatingOccluderKeepsItsLight) {
    SceneBuilder sb;
    const auto wall = sb.material(Vec3(0.6f, 0.5f, 0.4f), Vec3::Zero());
    const auto lamp = sb.material(Vec3::Constant(0.3f), Vec3(4, 4, 4));
    // Inward walls and floor; the whole ceiling is the light (a light hung
    // below a ceiling would lose what reaches its back, which neither emits
    // nor receives).
    sb.box_inward(Vec3::Zero(), Vec3(2, 2, 2), wall);
    sb.scene.prim_material[3] = lamp;  // the +y face
    // The occluder: a box with outward faces floating in the middle.
    const float a = 0.6f, b = 1.2f;
    sb.quad({a, a, a}, {a, a, b}, {a, b, b}, {a, b, a}, wall);  // −x face, n = −x
    sb.quad({b, a, a}, {b, b, a}, {b, b, b}, {b, a, b}, wall);  // +x
    sb.quad({a, a, a}, {b, a, a}, {b, a, b}, {a, a, b}, wall);  // −y
    sb.quad({a, b, a}, {a, b, b}, {b, b, b}, {b, b, a}, wall);  // +y
    sb.quad({a, a, a}, {a, b, a}, {b, b, a}, {b, a, a}, wall);  // −z
    sb.quad({a, a, b}, {b, a, b}, {b, b, b}, {a, b, b}, wall);  // +z
    SolverParams p;
    p.eps = 1e-4;
    const Solution sol = solve(sb.scene, p);
    const SolveStats& st = sol.stats;
    EXPECT_LT(std::abs(st.escaped), 0.01 * st.emitted)
        << "escaped " << st.escaped << " of " << st.emitted;
    EXPECT_GT(st.absorbed, 0.99 * st.emitted);
    // Every surface, the occluder's underside included, receives light.
    for (std::uint32_t i = 0; i < sol.patches.size(); ++i)
        EXPECT_GT(sol.elements[i].radiosity.maxCoeff(), 0.0f) << "patch " << i;
}

}  // namespace
}  // namespace radiosity
