// The view-factor matrix of a small enclosure with liblcts: a 4 × 3 × 2.5 m
// room (walls facing inward) with a 1 m cube hanging 0.5 m above its floor, the
// matrix between the named surfaces, its closure report before and after
// enforcement, and the net heat flow with a warm floor.
//
//   example_view_factors
#include <cstdio>
#include <sstream>
#include <string>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/load.h"
#include "lcts/viewfactor/exchange.h"
#include "lcts/viewfactor/viewfactors.h"

namespace {

// One OBJ object per room surface, vertices counter-clockwise seen from the
// side that radiates.
const char* kRoom = R"(v 0 0 0
v 4 0 0
v 4 3 0
v 0 3 0
v 0 0 2.5
v 4 0 2.5
v 4 3 2.5
v 0 3 2.5
v 1.5 1 0.5
v 2.5 1 0.5
v 2.5 2 0.5
v 1.5 2 0.5
v 1.5 1 1.5
v 2.5 1 1.5
v 2.5 2 1.5
v 1.5 2 1.5
o floor
f 1 2 3 4
o ceiling
f 5 8 7 6
o south
f 1 5 6 2
o north
f 4 3 7 8
o west
f 1 4 8 5
o east
f 2 6 7 3
o cube
f 13 14 15 16
f 9 12 11 10
f 9 10 14 13
f 12 16 15 11
f 9 13 16 12
f 10 11 15 14
)";

}  // namespace

int main() {
    std::istringstream in(kRoom);
    const lcts::Scene scene = lcts::load_obj(in, "room.obj", ".");
    const lcts::SurfaceSet surfaces =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());

    lcts::ViewFactorParams params;  // shaft oracle, eps 1e-4
    lcts::ViewFactorMatrix m =
        lcts::compute_view_factors(surfaces, scene.geometry, &tree, params);
    const lcts::ViewFactorReport report =
        lcts::enforce_view_factors(m, lcts::Enforcement::Closure);

    std::printf("%-8s %6s", "F", "area");
    for (const std::string& name : m.names) std::printf(" %8s", name.c_str());
    std::printf(" %8s\n", "row sum");
    for (std::size_t i = 0; i < m.size(); ++i) {
        std::printf("%-8s %6.2f", m.names[i].c_str(), m.area[i]);
        for (std::size_t j = 0; j < m.size(); ++j) std::printf(" %8.5f", m.f(i, j));
        std::printf(" %8.5f\n", report.row_sum_before[i]);
    }
    std::printf("max |row sum - 1|: %.2e before, %.2e after closure\n",
                report.max_row_sum_error_before, report.max_row_sum_error_after);
    std::printf("max reciprocity error: %.2e before, %.2e after\n",
                report.max_reciprocity_error_before, report.max_reciprocity_error_after);
    std::printf("estimated visibility error of a row sum: %.2e; %llu rays, %.3f s\n",
                report.max_row_sum_bound, static_cast<unsigned long long>(m.stats.rays),
                m.stats.seconds);

    // A floor at 35 °C, everything else at 20 °C, emissivity 0.9.
    std::vector<double> t(m.size(), 293.15), e(m.size(), 0.9);
    t[0] = 308.15;
    const lcts::ExchangeResult q = lcts::solve_exchange(m, t, e);
    for (std::size_t i = 0; i < m.size(); ++i)
        std::printf("Q(%s) = %.1f W\n", m.names[i].c_str(), q.net_flow[i]);
    return 0;
}
