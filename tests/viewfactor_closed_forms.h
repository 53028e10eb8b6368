#pragma once
// Closed-form view factors from Howell's catalogue (REFERENCES §5), used as
// test oracles.

#include <cmath>
#include <numbers>

namespace lcts::test {

/// Directly opposed parallel a×b rectangles at distance c.
inline double parallel_rectangles(double a, double b, double c) {
    const double x = a / c, y = b / c;
    const double x2 = x * x, y2 = y * y;
    const double s = std::log(std::sqrt((1 + x2) * (1 + y2) / (1 + x2 + y2))) +
                     x * std::sqrt(1 + y2) * std::atan(x / std::sqrt(1 + y2)) +
                     y * std::sqrt(1 + x2) * std::atan(y / std::sqrt(1 + x2)) -
                     x * std::atan(x) - y * std::atan(y);
    return 2.0 / (std::numbers::pi * x * y) * s;
}

/// From a w×l rectangle to an h×l rectangle, perpendicular, sharing the edge
/// of length l.
inline double perpendicular_rectangles(double w, double h, double l) {
    const double W = w / l, H = h / l;
    const double W2 = W * W, H2 = H * H, S = W2 + H2;
    const double q = std::sqrt(S);
    const double log_arg = (1 + W2) * (1 + H2) / (1 + S) *
                           std::pow(W2 * (1 + S) / ((1 + W2) * S), W2) *
                           std::pow(H2 * (1 + S) / ((1 + H2) * S), H2);
    return 1.0 / (std::numbers::pi * W) *
           (W * std::atan(1 / W) + H * std::atan(1 / H) - q * std::atan(1 / q) +
            0.25 * std::log(log_arg));
}

/// Coaxial parallel disks of radii r1 (from) and r2 (to) at distance h.
inline double coaxial_disks(double r1, double r2, double h) {
    const double R1 = r1 / h, R2 = r2 / h;
    const double X = 1 + (1 + R2 * R2) / (R1 * R1);
    return 0.5 * (X - std::sqrt(X * X - 4 * (R2 / R1) * (R2 / R1)));
}

}  // namespace lcts::test
