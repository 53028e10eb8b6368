// The net radiation method against the two-plate and concentric-surface
// closed forms (REFERENCES §8).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "lcts/kdtree/kdtree.h"
#include "lcts/scene/load.h"
#include "lcts/viewfactor/exchange.h"

namespace {

constexpr double kSigma = lcts::kStefanBoltzmann;

lcts::ViewFactorMatrix matrix(std::vector<double> area, std::vector<double> f) {
    lcts::ViewFactorMatrix m;
    for (std::size_t i = 0; i < area.size(); ++i) {
        m.names.push_back("s" + std::to_string(i));
        m.emissivity.push_back(1.0);
    }
    m.area = std::move(area);
    m.F = std::move(f);
    m.bound.assign(m.F.size(), 0.0);
    return m;
}

TEST(Exchange, InfiniteParallelPlates) {
    // Facing plates that see only each other (F12 = F21 = 1).
    const lcts::ViewFactorMatrix m = matrix({2.0, 2.0}, {0, 1, 1, 0});
    for (const auto& [e1, e2] :
         {std::pair{0.8, 0.3}, {1.0, 1.0}, {0.05, 0.9}, {1.0, 0.2}}) {
        const double t1 = 900.0, t2 = 300.0;
        const lcts::ExchangeResult r =
            lcts::solve_exchange(m, std::vector{t1, t2}, std::vector{e1, e2});
        const double q =
            kSigma * (std::pow(t1, 4) - std::pow(t2, 4)) / (1 / e1 + 1 / e2 - 1);
        EXPECT_NEAR(r.net_flux[0], q, 1e-9 * q) << e1 << " " << e2;
        EXPECT_NEAR(r.net_flow[0], 2.0 * q, 2e-9 * q);
        EXPECT_NEAR(r.net_flow[0] + r.net_flow[1], 0.0, 1e-9 * q);
        // J_1 = σT⁴ − q (1 − ε)/ε
        EXPECT_NEAR(r.radiosity[0], kSigma * std::pow(t1, 4) - q * (1 - e1) / e1,
                    1e-9 * q);
    }
}

TEST(Exchange, ConcentricSurfacesIdealMatrix) {
    const double a1 = 1.0, a2 = 4.0, e1 = 0.6, e2 = 0.25, t1 = 500, t2 = 320;
    const lcts::ViewFactorMatrix m = matrix({a1, a2}, {0, 1, a1 / a2, 1 - a1 / a2});
    const lcts::ExchangeResult r =
        lcts::solve_exchange(m, std::vector{t1, t2}, std::vector{e1, e2});
    const double q = kSigma * (std::pow(t1, 4) - std::pow(t2, 4)) /
                     (1 / e1 + (a1 / a2) * (1 / e2 - 1));
    EXPECT_NEAR(r.net_flux[0], q, 1e-9 * q);
    EXPECT_NEAR(r.net_flow[0] + r.net_flow[1], 0.0, 1e-9 * q * a1);
}

TEST(Exchange, ConcentricCubesFromGeometry) {
    // A cube of side 1 (faces out) centred in a cube of side 3 (faces in):
    // F(inner→outer) = 1, so the concentric-surface formula holds exactly
    // with each cube one surface; the outer cube's self view factor comes
    // from the computed, occluded matrix.
    std::ostringstream s;
    int v = 0;
    auto cube = [&](const char* name, double lo, double hi, bool inward) {
        s << "o " << name << '\n';
        const double c[8][3] = {{lo, lo, lo}, {hi, lo, lo}, {hi, hi, lo}, {lo, hi, lo},
                                {lo, lo, hi}, {hi, lo, hi}, {hi, hi, hi}, {lo, hi, hi}};
        for (const auto& p : c) s << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
        // Faces counter-clockwise seen from outside.
        const int f[6][4] = {{1, 4, 3, 2}, {5, 6, 7, 8}, {1, 2, 6, 5},
                             {4, 8, 7, 3}, {1, 5, 8, 4}, {2, 3, 7, 6}};
        for (const auto& q : f) {
            s << 'f';
            for (int k = 0; k < 4; ++k) s << ' ' << v + q[inward ? 3 - k : k];
            s << '\n';
        }
        v += 8;
    };
    cube("inner", 1, 2, false);
    cube("outer", 0, 3, true);
    std::istringstream in(s.str());
    const lcts::Scene scene = lcts::load_obj(in, "cubes.obj", ".");
    const lcts::SurfaceSet set =
        lcts::make_surfaces(scene, lcts::SurfaceGrouping::Object);
    ASSERT_EQ(set.surfaces.size(), 2u);
    const lcts::KdTree tree(scene.geometry, lcts::KdBuildParams::standard());
    lcts::ViewFactorParams params;
    params.eps = 1e-4;
    lcts::ViewFactorMatrix m =
        lcts::compute_view_factors(set, scene.geometry, &tree, params);
    // Before enforcement: the inner cube sees only the outer one.
    EXPECT_NEAR(m.f(0, 1), 1.0, 1e-6);
    EXPECT_NEAR(m.f(1, 0), 6.0 / 54.0, 1e-6);
    const lcts::ViewFactorReport rep =
        lcts::enforce_view_factors(m, lcts::Enforcement::Closure);
    EXPECT_LT(rep.max_row_sum_error_before, 2e-3);
    EXPECT_LT(rep.max_row_sum_error_after, 1e-9);

    const double e1 = 0.7, e2 = 0.4, t1 = 800, t2 = 300;
    const lcts::ExchangeResult r =
        lcts::solve_exchange(m, std::vector{t1, t2}, std::vector{e1, e2});
    const double a1 = 6.0, a2 = 54.0;
    const double q = kSigma * (std::pow(t1, 4) - std::pow(t2, 4)) /
                     (1 / e1 + (a1 / a2) * (1 / e2 - 1));
    EXPECT_NEAR(r.net_flux[0], q, 1e-6 * q);
    EXPECT_NEAR(r.net_flow[0] + r.net_flow[1], 0.0, 1e-9 * q * a1);
    EXPECT_NEAR(r.to_surroundings, 0.0, 1e-9 * q * a1);
}

TEST(Exchange, OpenSurfacesLoseHeatToTheSurroundings) {
    // One black plate alone: Q = A σ (T⁴ − T_amb⁴).
    const lcts::ViewFactorMatrix m = matrix({3.0}, {0.0});
    const lcts::ExchangeResult r =
        lcts::solve_exchange(m, std::vector{400.0}, std::vector{1.0}, 300.0);
    EXPECT_NEAR(r.net_flow[0], 3.0 * kSigma * (std::pow(400.0, 4) - std::pow(300.0, 4)),
                1e-9);
    EXPECT_NEAR(r.to_surroundings, r.net_flow[0], 1e-12);
    EXPECT_THROW(lcts::solve_exchange(m, std::vector{-1.0}, std::vector{1.0}),
                 std::invalid_argument);
    EXPECT_THROW(lcts::solve_exchange(m, std::vector{300.0}, std::vector{1.5}),
                 std::invalid_argument);
}

}  // namespace
