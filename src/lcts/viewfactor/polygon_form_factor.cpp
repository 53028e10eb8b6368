#include "lcts/viewfactor/polygon_form_factor.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "lcts/geometry/polygon.h"

namespace lcts {
namespace {

// Gauss–Legendre rule of order kOrder on [-1, 1], by Newton's iteration on the
// Legendre polynomial (three-term recurrence).
constexpr int kOrder = 8;
struct GaussRule {
    std::array<double, kOrder> x{}, w{};
    GaussRule() {
        for (int i = 0; i < kOrder; ++i) {
            double z = std::cos(std::numbers::pi * (i + 0.75) / (kOrder + 0.5));
            double dp = 1.0;
            for (int it = 0; it < 100; ++it) {
                double p0 = 1.0, p1 = z;
                for (int k = 2; k <= kOrder; ++k) {
                    const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = kOrder * (z * p1 - p0) / (z * z - 1.0);
                const double dz = p1 / dp;
                z -= dz;
                if (std::abs(dz) < 1e-16) break;
            }
            x[i] = z;
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
    }
};
const GaussRule& gauss_rule() {
    static const GaussRule rule;
    return rule;
}

// ∫ ln √(x² + h²) dx without its −x term (which cancels over closed contours):
// ½ x ln(x² + h²) + h atan(x / h).
double log_antiderivative(double x, double h) {
    double g = 0.0;
    const double r2 = x * x + h * h;
    if (x != 0.0 && r2 > 0.0) g += 0.5 * x * std::log(r2);
    if (h > 0.0) g += h * std::atan(x / h);
    return g;
}

struct Edge {
    Vec3d a, u;  // start and unit direction
    double length = 0.0;
};

// ∫_0^{L_j} ln |p − q(t)| dt for q(t) = e.a + t·e.u (again without −L_j).
double edge_log_integral(const Vec3d& p, const Edge& e) {
    const Vec3d d = p - e.a;
    const double tau = d.dot(e.u);
    const double h = d.cross(e.u).norm();
    return log_antiderivative(e.length - tau, h) - log_antiderivative(-tau, h);
}

// ∫_lo^hi f over edge i by one Gauss–Legendre rule.
double gauss(const Edge& ei, const Edge& ej, double lo, double hi) {
    const GaussRule& r = gauss_rule();
    const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    double sum = 0.0;
    for (int k = 0; k < kOrder; ++k)
        sum += r.w[k] * edge_log_integral(ei.a + (mid + half * r.x[k]) * ei.u, ej);
    return sum * half;
}

// Adaptive bisection until two halves agree with the whole within `tol`.
double adaptive(const Edge& ei, const Edge& ej, double lo, double hi, double whole,
                double tol, int depth) {
    const double mid = 0.5 * (lo + hi);
    const double left = gauss(ei, ej, lo, mid), right = gauss(ei, ej, mid, hi);
    if (depth <= 0 || std::abs(left + right - whole) <= tol) return left + right;
    return adaptive(ei, ej, lo, mid, left, 0.5 * tol, depth - 1) +
           adaptive(ei, ej, mid, hi, right, 0.5 * tol, depth - 1);
}

// Distance between segments [p, p + L_p u] and [q, q + L_q w] (unit u, w).
double segment_distance(const Edge& p, const Edge& q) {
    const Vec3d r = p.a - q.a;
    const double b = p.u.dot(q.u), c = p.u.dot(r), f = q.u.dot(r);
    const double denom = 1.0 - b * b;
    double s = denom > 1e-12 ? std::clamp((b * f - c) / denom, 0.0, p.length) : 0.0;
    double t = b * s + f;
    if (t < 0.0 || t > q.length) {
        t = std::clamp(t, 0.0, q.length);
        s = std::clamp(b * t - c, 0.0, p.length);
    }
    return (p.a + s * p.u - (q.a + t * q.u)).norm();
}

// ∫_{edge i} ∫_{edge j} ln r ds dt, split at the parameters of edge i closest
// to edge j's end points and to its line when the edges come close.
double edge_pair_integral(const Edge& ei, const Edge& ej, double tol, int depth) {
    const double gap = segment_distance(ei, ej);
    const double longest = std::max(ei.length, ej.length);
    // Far apart, ln r is analytic well beyond the edge (convergence radius of
    // order gap/length): one rule is accurate to ~(length/2gap)^16.
    if (gap > 4.0 * longest) return gauss(ei, ej, 0.0, ei.length);
    std::array<double, 5> cuts{};
    std::size_t n = 0;
    cuts[n++] = 0.0;
    if (gap < longest) {
        auto add = [&](double s) {
            if (s > 1e-12 * ei.length && s < (1.0 - 1e-12) * ei.length) cuts[n++] = s;
        };
        add((ej.a - ei.a).dot(ei.u));
        add((ej.a + ej.length * ej.u - ei.a).dot(ei.u));
        const double b = ei.u.dot(ej.u);
        const double denom = 1.0 - b * b;
        if (denom > 1e-12) {
            const Vec3d r = ei.a - ej.a;
            add((b * ej.u.dot(r) - ei.u.dot(r)) / denom);
        }
        for (std::size_t i = 2; i < n; ++i)  // insertion sort of at most 3 cuts
            for (std::size_t k = i; k > 1 && cuts[k] < cuts[k - 1]; --k)
                std::swap(cuts[k], cuts[k - 1]);
    }
    cuts[n++] = ei.length;
    double sum = 0.0;
    const double piece_tol = tol / static_cast<double>(n - 1);
    for (std::size_t k = 0; k + 1 < n; ++k) {
        const double lo = cuts[k], hi = cuts[k + 1];
        if (!(hi > lo)) continue;
        sum += adaptive(ei, ej, lo, hi, gauss(ei, ej, lo, hi), piece_tol, depth);
    }
    return sum;
}

// The mean of a polygon's vertices.
Vec3d centroid(std::span<const Vec3d> poly) {
    Vec3d c = Vec3d::Zero();
    for (const Vec3d& p : poly) c += p;
    return c / static_cast<double>(poly.size());
}

std::vector<Edge> edges_of(const std::vector<Vec3d>& poly, const Vec3d& center,
                           double scale) {
    std::vector<Edge> edges;
    const std::size_t m = poly.size();
    for (std::size_t i = 0; i < m; ++i) {
        const Vec3d p = (poly[i] - center) / scale;
        const Vec3d q = (poly[(i + 1) % m] - center) / scale;
        const double len = (q - p).norm();
        if (!(len > 0.0)) continue;
        edges.push_back({p, (q - p) / len, len});
    }
    return edges;
}

}  // namespace

Vec3d newell_normal_d(std::span<const Vec3d> poly) {
    Vec3d n = Vec3d::Zero();
    const std::size_t m = poly.size();
    for (std::size_t i = 0; i < m; ++i) {
        const Vec3d& p = poly[i];
        const Vec3d& q = poly[(i + 1) % m];
        n.x() += (p.y() - q.y()) * (p.z() + q.z());
        n.y() += (p.z() - q.z()) * (p.x() + q.x());
        n.z() += (p.x() - q.x()) * (p.y() + q.y());
    }
    return n;
}

double polygon_area(std::span<const Vec3d> poly) {
    return 0.5 * newell_normal_d(poly).norm();
}

std::pair<std::vector<Vec3d>, std::vector<Vec3d>> exchanging_parts(
    std::span<const Vec3d> a, std::span<const Vec3d> b) {
    if (a.size() < 3 || b.size() < 3) return {};
    const Vec3d na = newell_normal_d(a), nb = newell_normal_d(b);
    if (!(na.norm() > 0.0) || !(nb.norm() > 0.0)) return {};
    std::pair<std::vector<Vec3d>, std::vector<Vec3d>> parts;
    clip_polygon_front(a, nb.normalized(), centroid(b), parts.first);
    clip_polygon_front(b, na.normalized(), centroid(a), parts.second);
    return parts;
}

double polygon_exchange_area(std::span<const Vec3d> a, std::span<const Vec3d> b,
                             const ContourOptions& options) {
    // Only what lies in front of the other polygon exchanges radiation.
    const auto [a_front, b_front] = exchanging_parts(a, b);
    if (a_front.size() < 3 || b_front.size() < 3) return 0.0;
    const Vec3d ua = newell_normal_d(a).normalized(),
                ub = newell_normal_d(b).normalized();
    const Vec3d ca = centroid(a), cb = centroid(b);
    // Nothing in front by more than rounding (coplanar, touching the plane
    // only, or faces of a convex solid meeting at an edge, from float input).
    auto height = [](const std::vector<Vec3d>& poly, const Vec3d& n, const Vec3d& o) {
        double h = 0.0;
        for (const Vec3d& p : poly) h = std::max(h, n.dot(p - o));
        return h;
    };
    const double size = std::max((a[0] - cb).norm(), (b[0] - ca).norm());
    if (height(a_front, ub, cb) <= 1e-6 * size || height(b_front, ua, ca) <= 1e-6 * size)
        return 0.0;

    // Work in coordinates centred on the pair and scaled to unit size, so ln r
    // stays of order one and the tolerance is relative to the pair's size.
    Aabb box;
    for (const Vec3d& p : a_front) box.extend(p.cast<float>());
    for (const Vec3d& p : b_front) box.extend(p.cast<float>());
    const Vec3d center = box.center().cast<double>();
    const double scale = std::max(1e-300, static_cast<double>(box.extent().maxCoeff()));
    const std::vector<Edge> ea = edges_of(a_front, center, scale);
    const std::vector<Edge> eb = edges_of(b_front, center, scale);

    const std::size_t pairs = std::max<std::size_t>(1, ea.size() * eb.size());
    const double tol = options.tolerance / static_cast<double>(pairs);
    double sum = 0.0;
    for (const Edge& ei : ea) {
        for (const Edge& ej : eb) {
            const double c = ei.u.dot(ej.u);
            if (std::abs(c) < 1e-15) continue;
            sum += c * edge_pair_integral(ei, ej, tol / std::abs(c), options.max_depth);
        }
    }
    // With both contours counter-clockwise about their front normals the
    // double contour integral of ln r is 2π A_a F_ab.
    const double result = sum * scale * scale / (2.0 * std::numbers::pi);
    return std::max(0.0, result);
}

double polygon_form_factor(std::span<const Vec3d> a, std::span<const Vec3d> b,
                           const ContourOptions& options) {
    const double area = polygon_area(a);
    if (!(area > 0.0)) return 0.0;
    return polygon_exchange_area(a, b, options) / area;
}

}  // namespace lcts
