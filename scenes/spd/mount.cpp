// Mount: a fractal mountain after Carpenter's midpoint subdivision, extended
// to a square grid, with a pyramid of four glass spheres in front of it and
// one light. The square [-1, 1]^2 (corner heights 0) is subdivided SF times;
// each new edge midpoint is the mean of the edge's ends and each new centre
// the mean of its square's corners, displaced by a normal deviate times the
// rise height r = (half the square's side) * R, times 1.4142136 for centres,
// where R = sqrt((2 / 2^(1/(D-1)))^2 - 1) for the fractal dimension D = 2.2.
// The 4^SF cells are written in quadtree order (lower left, lower right, upper
// right, upper left), each as two triangles: 2 * 4^SF polygons.
//
// The deviates are the published generator's, so the heights match its file:
// the grid point (x, y) (in finest-grid steps) seeds a deviate with
// 21 + ((x << (23-SF)) + (y << (15-SF)) + (x << (7-SF))) & 0xffff, a hash
// that is known to repeat (the published scenes keep it); the seed drives the
// LCG ix <- (28411 + 8121 ix) mod 134456 and the polar Box–Muller method.
// A point shared by two squares gets one seed and hence one height.
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "scenes/spd/scenes.h"

namespace lcts::spd {
namespace {

constexpr double kFractalDimension = 2.2;
constexpr std::uint64_t kMountainNumber = 21;

// a << k, or a >> -k when k is negative (sizes above 7, which the published
// generator does not define).
std::uint64_t shift(std::uint64_t a, int k) {
    return k >= 0 ? a << k : a >> -k;
}

// The seed of the deviate at grid point (x, y) of a size-SF mountain.
std::uint64_t seed_at(int x, int y, int size) {
    const auto ux = static_cast<std::uint64_t>(x), uy = static_cast<std::uint64_t>(y);
    return kMountainNumber +
           ((shift(ux, 23 - size) + shift(uy, 15 - size) + shift(ux, 7 - size)) & 0xffff);
}

// A standard normal deviate from `seed`: pairs of LCG values give points of
// [-1, 1)^2 until one falls inside the unit circle (polar method).
double gaussian(std::uint64_t seed) {
    constexpr std::uint64_t kModulus = 134456, kMultiplier = 8121, kIncrement = 28411;
    std::uint64_t b = seed;
    double v1 = 0.0, r = 0.0;
    do {
        const std::uint64_t a = (kIncrement + b * kMultiplier) % kModulus;
        b = (kIncrement + a * kMultiplier) % kModulus;
        v1 = static_cast<double>(a) * 2.0 / static_cast<double>(kModulus) - 1.0;
        const double v2 =
            static_cast<double>(b) * 2.0 / static_cast<double>(kModulus) - 1.0;
        r = v1 * v1 + v2 * v2;
    } while (r >= 1.0);
    return v1 * std::sqrt(-2.0 * std::log(r) / r);
}

class HeightField {
  public:
    explicit HeightField(int levels) : m_n(1 << levels), m_h((m_n + 1) * (m_n + 1), 0.0) {
        const double ratio = 2.0 / std::exp(std::log(2.0) / (kFractalDimension - 1.0));
        const double roughness = std::sqrt(ratio * ratio - 1.0);
        for (int s = m_n; s > 1; s /= 2) {
            const int hs = s / 2;
            const double rise = hs * 2.0 / m_n * roughness;
            const auto deviate = [&](int x, int y) {
                return gaussian(seed_at(x, y, levels));
            };
            // Edge midpoints
            for (int y = 0; y <= m_n; y += s)
                for (int x = 0; x < m_n; x += s)
                    at(x + hs, y) =
                        (at(x, y) + at(x + s, y)) / 2.0 + rise * deviate(x + hs, y);
            for (int x = 0; x <= m_n; x += s)
                for (int y = 0; y < m_n; y += s)
                    at(x, y + hs) =
                        (at(x, y) + at(x, y + s)) / 2.0 + rise * deviate(x, y + hs);
            // Centres
            for (int y = 0; y < m_n; y += s)
                for (int x = 0; x < m_n; x += s)
                    at(x + hs, y + hs) =
                        (at(x, y) + at(x + s, y) + at(x + s, y + s) + at(x, y + s)) /
                            4.0 +
                        1.4142136 * rise * deviate(x + hs, y + hs);
        }
    }
    int n() const { return m_n; }
    double& at(int x, int y) { return m_h[y * (m_n + 1) + x]; }
    V3 point(int x, int y) const {
        const double step = 2.0 / m_n;
        return {-1.0 + x * step, -1.0 + y * step, m_h[y * (m_n + 1) + x]};
    }

  private:
    int m_n;
    std::vector<double> m_h;
};

// Quadtree order over the cells of the square with corner (x, y) and side s.
void write_cells(NffWriter& w, const HeightField& f, int x, int y, int s) {
    if (s == 1) {
        const V3 p00 = f.point(x, y), p10 = f.point(x + 1, y);
        const V3 p11 = f.point(x + 1, y + 1), p01 = f.point(x, y + 1);
        const std::array<V3, 3> a = {p00, p10, p11}, b = {p11, p01, p00};
        w.polygon(a);
        w.polygon(b);
        return;
    }
    const int h = s / 2;
    write_cells(w, f, x, y, h);
    write_cells(w, f, x + h, y, h);
    write_cells(w, f, x + h, y + h, h);
    write_cells(w, f, x, y + h, h);
}

}  // namespace

void write_mount(NffWriter& w, int size) {
    w.background(kSpdBackground);
    w.viewpoint({-1.6, 1.6, 1.7}, {0, 0, 0}, {0, 0, 1}, 45, 0.01, 512);
    w.light({-100, -100, 100});

    // Four touching glass spheres: three on a triangle, one on top.
    const double r = 0.17;
    const V3 base{-0.8, 0.8, 0.930598};
    const double ring = 2.0 * r / std::sqrt(3.0);
    const double rise = 2.0 * r * std::sqrt(2.0 / 3.0);
    w.material({{1, 1, 1}, 0.1, 0.1, 101.148, 0.9, 1.5});
    w.sphere(base + V3{0, 0, rise}, r);
    for (int k = 0; k < 3; ++k) {
        const double a = (-45.0 + 120.0 * k) * std::numbers::pi / 180.0;
        w.sphere(base + V3{ring * std::cos(a), ring * std::sin(a), 0}, r);
    }

    w.material({{0.5, 0.45, 0.35}, 1, 0, 100000, 0, 0});
    const HeightField field(size);
    write_cells(w, field, 0, 0, field.n());
}

}  // namespace lcts::spd
