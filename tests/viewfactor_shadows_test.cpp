// Exact shadows from a point: the point-to-polygon form factor against its
// closed form, shadows against their construction, the hidden form factor of
// overlapping blockers and the hidden exchange of a pair against brute-force
// Monte Carlo.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "lcts/viewfactor/polygon_form_factor.h"
#include "lcts/viewfactor/shadows.h"

namespace lcts {
namespace {

using Poly = std::vector<Vec3d>;

// Square [x0,x1]×[y0,y1] at height z, facing down (−z) or up.
Poly square(double x0, double x1, double y0, double y1, double z, bool up) {
    Poly p{{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
    if (!up) std::reverse(p.begin(), p.end());
    return p;
}

// The form factor from a differential area to a parallel rectangle of sides
// a, b at distance c with one corner above it (Howell's catalogue, B-3).
double corner_form_factor(double a, double b, double c) {
    const double x = a / c, y = b / c;
    return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
            y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
           (2 * std::numbers::pi);
}

bool crosses(const Vec3d& o, const Vec3d& d, double t_max, const Poly& p) {
    const Vec3d n = newell_normal_d(p).normalized();
    const double den = n.dot(d);
    if (std::abs(den) < 1e-15) return false;
    const double t = n.dot(p[0] - o) / den;
    if (t <= 0 || t >= t_max) return false;
    const Vec3d q = o + t * d;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (n.dot((p[(i + 1) % p.size()] - p[i]).cross(q - p[i])) < 0) return false;
    return true;
}

// Cosine-weighted directions from x (normal nx, frame t1, t2) toward the plane
// z = 1: the share reaching the unit-area source [0,1]² hidden by a blocker.
double monte_carlo_hidden(const Vec3d& x, const std::vector<Poly>& blockers, int n,
                          std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    long hidden = 0;
    for (int k = 0; k < n; ++k) {
        const double phi = 2 * std::numbers::pi * u(rng), r = std::sqrt(u(rng));
        const Vec3d d(r * std::cos(phi), r * std::sin(phi), std::sqrt(1 - r * r));
        const double t = (1 - x.z()) / d.z();
        const Vec3d q = x + t * d;
        if (q.x() < 0 || q.x() > 1 || q.y() < 0 || q.y() > 1) continue;
        for (const Poly& b : blockers)
            if (crosses(x, d, t, b)) {
                ++hidden;
                break;
            }
    }
    return static_cast<double>(hidden) / n;
}

TEST(Shadows, PointFormFactorMatchesTheClosedForm) {
    const Vec3d x(0.2, 0.3, 0), up(0, 0, 1);
    // Four corner rectangles around the point's foot.
    const double expected =
        corner_form_factor(0.2, 0.3, 1) + corner_form_factor(0.8, 0.3, 1) +
        corner_form_factor(0.2, 0.7, 1) + corner_form_factor(0.8, 0.7, 1);
    EXPECT_NEAR(point_polygon_form_factor(x, up, square(0, 1, 0, 1, 1, false)), expected,
                1e-12);
    EXPECT_NEAR(point_polygon_form_factor(x, up, square(0, 1, 0, 1, 1, true)), expected,
                1e-12);  // either vertex order
    EXPECT_EQ(point_polygon_form_factor(x, up, {}), 0.0);
}

TEST(Shadows, ASquareHalfWayUpCastsTwiceItsSize) {
    const Vec3d x(0, 0, 0), down(0, 0, -1);
    const Poly source = square(-1, 1, -1, 1, 1, false);
    const Poly shadow =
        shadow_on(x, source, down, square(-0.25, 0.25, -0.25, 0.25, 0.5, true));
    ASSERT_EQ(shadow.size(), 4u);
    EXPECT_NEAR(polygon_area(shadow), 1.0, 1e-12);
    for (const Vec3d& p : shadow) EXPECT_NEAR(p.z(), 1.0, 1e-12);
    // Behind the source, beside the pyramid, or behind the point: no shadow.
    EXPECT_TRUE(
        shadow_on(x, source, down, square(-0.2, 0.2, -0.2, 0.2, 1.5, true)).empty());
    EXPECT_TRUE(shadow_on(x, source, down, square(3, 4, 3, 4, 0.5, true)).empty());
    EXPECT_TRUE(
        shadow_on(x, source, down, square(-0.2, 0.2, -0.2, 0.2, -0.5, true)).empty());
    // A blocker larger than the pyramid: the whole source.
    EXPECT_NEAR(polygon_area(shadow_on(x, source, down, square(-2, 2, -2, 2, 0.5, true))),
                4.0, 1e-12);
    // A source with a repeated corner casts the same shadow.
    Poly repeated = source;
    repeated.insert(repeated.begin() + 1, repeated[1]);
    EXPECT_NEAR(polygon_area(shadow_on(x, repeated, down,
                                       square(-0.25, 0.25, -0.25, 0.25, 0.5, true))),
                1.0, 1e-12);
}

TEST(Shadows, OverlappingBlockersHideTheirUnionOnce) {
    // The unit square at z = 1 seen from points below; blockers overlapping
    // each other (a closed box's faces do), one of them twice.
    const Vec3d down(0, 0, -1), up(0, 0, 1);
    const Poly source = square(0, 1, 0, 1, 1, false);
    const std::vector<Poly> blockers = {
        square(0.3, 0.6, 0.3, 0.6, 0.5, true),
        square(0.3, 0.6, 0.3, 0.6, 0.6, false),
        square(0.5, 0.8, 0.1, 0.5, 0.4, true),
        square(0.5, 0.8, 0.1, 0.5, 0.4, true),
        {{0.3, 0.3, 0.5}, {0.6, 0.3, 0.5}, {0.6, 0.3, 0.6}, {0.3, 0.3, 0.6}}};
    for (const Vec3d& x :
         {Vec3d(0.45, 0.45, 0.0), Vec3d(0.1, 0.8, 0.2), Vec3d(0.9, 0.2, 0.1)}) {
        const std::optional<double> h =
            hidden_form_factor(x, up, source, down, blockers, 64);
        ASSERT_TRUE(h);
        const double f = point_polygon_form_factor(x, up, source);
        EXPECT_LE(*h, f + 1e-12);
        const int n = 1'000'000;
        const double mc = monte_carlo_hidden(x, blockers, n, 11);
        EXPECT_NEAR(*h, mc, 4 * std::sqrt(mc * (1 - mc) / n) + 1e-9)
            << "at " << x.transpose();
    }
    // Too many pieces: no answer rather than a wrong one.
    EXPECT_FALSE(hidden_form_factor(Vec3d(0.45, 0.45, 0), up, source, down, blockers, 1));
}

TEST(Shadows, HiddenExchangeOfAPairAgainstMonteCarlo) {
    // Bottom square (up) to top square (down) one apart, a blocker between.
    const Poly bottom = square(0, 1, 0, 1, 0, true), top = square(0, 1, 0, 1, 1, false);
    std::vector<Vec3> bottom_f;
    for (const Vec3d& v : bottom) bottom_f.push_back(v.cast<float>());
    const std::vector<Poly> blockers = {square(0.2, 0.7, 0.3, 0.9, 0.5, true)};
    const double g = polygon_exchange_area(bottom, top);
    // The hidden exchange: the mean of A · cos cos / (π r²) over point pairs
    // whose segment crosses the blocker.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    const int n = 4'000'000;
    double sum = 0, sum2 = 0;
    for (int k = 0; k < n; ++k) {
        const double x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
        const double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
        const double r2 = (x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) + 1;
        const double f = mx > 0.2 && mx < 0.7 && my > 0.3 && my < 0.9
                             ? 1 / (std::numbers::pi * r2 * r2)
                             : 0.0;
        sum += f;
        sum2 += f * f;
    }
    const double ref = sum / n, ref_se = std::sqrt((sum2 / n - ref * ref) / (n - 1));
    // Several seeds: each within four of its own standard errors, and the
    // errors honest on average.
    double squared = 0.0, claimed = 0.0;
    for (std::uint64_t seed = 1; seed <= 16; ++seed) {
        const std::optional<HiddenExchange> h =
            hidden_exchange(bottom, bottom_f, top, g, blockers, 16, seed, 64);
        ASSERT_TRUE(h);
        EXPECT_NEAR(h->hidden, ref, 4 * std::hypot(h->error, ref_se)) << "seed " << seed;
        squared += (h->hidden - ref) * (h->hidden - ref);
        claimed += h->error * h->error;
    }
    EXPECT_LE(squared, 2.0 * claimed);
    // Nothing hides it: exactly 0; a blocker covering the hull: all of it.
    const std::optional<HiddenExchange> none =
        hidden_exchange(bottom, bottom_f, top, g, {}, 16, 1, 64);
    ASSERT_TRUE(none);
    EXPECT_EQ(none->hidden, 0.0);
    const std::vector<Poly> cover = {square(-1, 2, -1, 2, 0.5, true)};
    const std::optional<HiddenExchange> all =
        hidden_exchange(bottom, bottom_f, top, g, cover, 16, 1, 64);
    ASSERT_TRUE(all);
    EXPECT_NEAR(all->hidden, g, 1e-12 * g);
    EXPECT_NEAR(all->error, 0.0, 1e-12 * g);
}

}  // namespace
}  // namespace lcts
