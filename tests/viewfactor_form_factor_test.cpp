// The exact polygon-to-polygon form factor against Howell's closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "lcts/geometry/primitives.h"
#include "lcts/viewfactor/form_factor.h"
#include "lcts/viewfactor/polygon_form_factor.h"
#include "viewfactor_closed_forms.h"

namespace {

using lcts::Vec3d;
using Poly = std::vector<Vec3d>;

// Axis-aligned rectangle [x0,x1]×[y0,y1] at height z facing +z (up) or −z.
Poly floor_rect(double x0, double x1, double y0, double y1, double z, bool up) {
    Poly p{{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
    if (!up) std::reverse(p.begin(), p.end());
    return p;
}

// Rectangle [x0,x1]×[z0,z1] in the plane y = y0 facing +y.
Poly wall_rect(double x0, double x1, double z0, double z1, double y0) {
    return {{x0, y0, z0}, {x0, y0, z1}, {x1, y0, z1}, {x1, y0, z0}};
}

// Regular n-gon of radius r centred on the z axis at height z.
Poly disk(double r, double z, int n, bool up) {
    Poly p;
    for (int k = 0; k < n; ++k) {
        const double t = 2 * std::numbers::pi * k / n;
        p.emplace_back(r * std::cos(t), r * std::sin(t), z);
    }
    if (!up) std::reverse(p.begin(), p.end());
    return p;
}

TEST(PolygonFormFactor, ParallelSquares) {
    const double f = lcts::polygon_form_factor(floor_rect(0, 1, 0, 1, 0, true),
                                               floor_rect(0, 1, 0, 1, 1, false));
    EXPECT_NEAR(f, 0.19982489569838746, 1e-9);
}

TEST(PolygonFormFactor, ParallelRectanglesAgainstClosedForm) {
    for (const auto& [a, b, c] : {std::array<double, 3>{1, 2, 1},
                                  {3, 0.5, 2},
                                  {0.1, 0.1, 5},
                                  {10, 10, 0.1},
                                  {2, 1, 0.01}}) {
        const double f = lcts::polygon_form_factor(floor_rect(0, a, 0, b, 0, true),
                                                   floor_rect(0, a, 0, b, c, false));
        EXPECT_NEAR(f, lcts::test::parallel_rectangles(a, b, c), 1e-7)
            << a << " x " << b << " at " << c;
    }
    EXPECT_NEAR(lcts::test::parallel_rectangles(1, 2, 1), 0.285875, 1e-6);
}

TEST(PolygonFormFactor, PerpendicularSharingAnEdge) {
    const Poly floor = floor_rect(0, 1, 0, 1, 0, true);
    const Poly wall = wall_rect(0, 1, 0, 1, 0);
    EXPECT_NEAR(lcts::polygon_form_factor(floor, wall), 0.20004377607540316, 1e-8);
    EXPECT_NEAR(lcts::polygon_form_factor(wall, floor), 0.20004377607540316, 1e-8);
    for (const auto& [w, h, l] :
         {std::array<double, 3>{1, 2, 1}, {0.2, 3, 1}, {5, 0.5, 2}, {1, 1, 20}}) {
        const Poly fl = floor_rect(0, l, 0, w, 0, true);
        const Poly wa = wall_rect(0, l, 0, h, 0);
        EXPECT_NEAR(lcts::polygon_form_factor(fl, wa),
                    lcts::test::perpendicular_rectangles(w, h, l), 1e-7)
            << w << " " << h << " " << l;
    }
}

TEST(PolygonFormFactor, TouchingAtACornerBySuperposition) {
    // Floor [0,2]×[0,1] to wall x ∈ [0,2] (common edge of length 2), split into
    // unit squares: A F(floor→wall) = 2 A F(shared edge) + 2 A F(corner only).
    const double whole = 2.0 * lcts::test::perpendicular_rectangles(1, 1, 2);
    const double edge = lcts::test::perpendicular_rectangles(1, 1, 1);
    const double corner_expected = (whole - 2.0 * edge) / 2.0;
    const double corner = lcts::polygon_form_factor(floor_rect(0, 1, 0, 1, 0, true),
                                                    wall_rect(1, 2, 0, 1, 0));
    EXPECT_NEAR(corner, corner_expected, 1e-8);
}

TEST(PolygonFormFactor, UnitCubeClosure) {
    const Poly bottom = floor_rect(0, 1, 0, 1, 0, true);
    const Poly top = floor_rect(0, 1, 0, 1, 1, false);
    const Poly side = wall_rect(0, 1, 0, 1, 0);
    const double opposite = lcts::polygon_form_factor(bottom, top);
    const double adjacent = lcts::polygon_form_factor(bottom, side);
    EXPECT_NEAR(4 * adjacent + opposite, 1.0, 1e-8);
}

TEST(PolygonFormFactor, CoaxialDisksConvergeToTheDiskLimit) {
    for (const auto& [r1, r2, h] : {std::array<double, 3>{1, 1, 1}, {0.5, 2, 1}}) {
        const double exact = lcts::test::coaxial_disks(r1, r2, h);
        double prev_err = 1.0;
        for (int n : {64, 128, 256}) {
            const double f =
                lcts::polygon_form_factor(disk(r1, 0, n, true), disk(r2, h, n, false));
            const double err = std::abs(f - exact);
            // Inscribed polygons lose O(1/n²) of their area.
            EXPECT_LT(err, 20.0 / (n * n)) << n;
            if (prev_err < 1.0) {
                EXPECT_LT(err, 0.3 * prev_err) << n;
            }
            prev_err = err;
        }
    }
    EXPECT_NEAR(lcts::test::coaxial_disks(1, 1, 1), (3 - std::sqrt(5.0)) / 2, 1e-15);
}

TEST(PolygonFormFactor, Reciprocity) {
    const Poly a{{0, 0, 0}, {1, 0, 0.2}, {0.7, 1, 0}};
    const Poly b{{0.2, 0.1, 1.1}, {0.5, 1.2, 1.5}, {1.5, 0.3, 2}, {2, 0, 1}};
    const double ab = lcts::polygon_exchange_area(a, b);
    const double ba = lcts::polygon_exchange_area(b, a);
    EXPECT_GT(ab, 0.0);
    EXPECT_NEAR(ab, ba, 1e-12 * std::abs(ab) + 1e-15);
}

TEST(PolygonFormFactor, AgainstThePointFormulaOnAGrid) {
    // Tilted, offset pair: the area average of the differential-area formula by
    // a fine midpoint rule on the receiver.
    const Poly a = floor_rect(0, 1, 0, 1, 0, true);
    const std::vector<lcts::Vec3> b{
        {0.3f, -0.2f, 0.5f}, {1.4f, 0.1f, 0.9f}, {1.1f, 1.3f, 1.6f}, {0.2f, 0.9f, 1.2f}};
    Poly bd;
    for (const auto& v : b) bd.push_back(v.cast<double>());
    const Vec3d nb = lcts::newell_normal(b).normalized();
    const int k = 400;
    double sum = 0.0;
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i)
            sum += lcts::point_polygon_form_factor(Vec3d((i + 0.5) / k, (j + 0.5) / k, 0),
                                                   Vec3d(0, 0, 1), b, -nb);
    // The point formula takes the source's front as the side facing the
    // receiver; b's vertex order faces away from a here, so reverse it.
    std::reverse(bd.begin(), bd.end());
    EXPECT_NEAR(lcts::polygon_form_factor(a, bd), sum / (k * k), 2e-6);
}

TEST(PolygonFormFactor, OnlyTheFrontPartCounts) {
    // A wall crossing the floor's plane: only its upper half sees the floor.
    const Poly floor = floor_rect(0, 1, 0, 1, 0, true);
    const double full = lcts::polygon_form_factor(floor, wall_rect(0, 1, -1, 1, 0));
    const double upper = lcts::polygon_form_factor(floor, wall_rect(0, 1, 0, 1, 0));
    EXPECT_NEAR(full, upper, 1e-10);
    // Coplanar and back-to-back pairs exchange nothing.
    EXPECT_EQ(lcts::polygon_form_factor(floor, floor_rect(1, 2, 0, 1, 0, true)), 0.0);
    EXPECT_EQ(lcts::polygon_form_factor(floor, floor_rect(0, 1, 0, 1, -1, true)), 0.0);
    EXPECT_EQ(lcts::polygon_form_factor(floor, floor_rect(0, 1, 0, 1, 1, true)), 0.0);
}

}  // namespace
