#include "lcts/viewfactor/shadows.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "lcts/geometry/polygon.h"
#include "lcts/viewfactor/polygon_form_factor.h"
#include "lcts/visibility/oracle.h"

namespace lcts {
namespace {

double largest_extent(std::span<const Vec3d> poly) {
    double size = 0.0;
    for (const Vec3d& p : poly) size = std::max(size, (p - poly.front()).norm());
    return size;
}

// shadow_on, written to `out` (scratch: `tmp`).
void shadow_into(const Vec3d& x, std::span<const Vec3d> source, const Vec3d& ns,
                 double size, std::span<const Vec3d> blocker, std::vector<Vec3d>& out,
                 std::vector<Vec3d>& tmp) {
    out.clear();
    if (source.size() < 3) return;
    const double hx = ns.dot(x - source[0]);
    if (!(hx > 0.0)) return;
    // The pyramid: in front of the source's plane, inside the planes through
    // x and each source edge.
    clip_polygon_front(blocker, ns, source[0], out);
    Vec3d centre = Vec3d::Zero();
    for (const Vec3d& s : source) centre += s;
    centre /= static_cast<double>(source.size());
    const std::size_t m = source.size();
    for (std::size_t k = 0; k < m && out.size() >= 3; ++k) {
        // A repeated corner has no edge to bound the pyramid by.
        if ((source[(k + 1) % m] - source[k]).norm() <= 1e-9 * size) continue;
        Vec3d side = (source[k] - x).cross(source[(k + 1) % m] - x);
        if (side.dot(centre - x) < 0.0) side = -side;
        clip_polygon_front(out, side, x, tmp);
        out.swap(tmp);
    }
    if (out.size() < 3) {
        out.clear();
        return;
    }
    // Central projection from x onto the source's plane.
    for (Vec3d& p : out) {
        const double rest = std::max(hx - ns.dot(p - source[0]), 1e-12 * hx);
        p = x + (hx / rest) * (p - x);
    }
}

}  // namespace

double point_polygon_form_factor(const Vec3d& x, const Vec3d& nx,
                                 std::span<const Vec3d> poly) {
    const std::size_t m = poly.size();
    if (m < 3) return 0.0;
    double sum = 0.0;
    for (std::size_t k = 0; k < m; ++k) {
        const Vec3d a = poly[k] - x, b = poly[(k + 1) % m] - x;
        const Vec3d c = a.cross(b);
        const double cn = c.norm();
        if (!(cn > 0.0)) continue;
        sum += std::atan2(cn, a.dot(b)) * nx.dot(c) / cn;
    }
    return std::abs(sum) / (2.0 * std::numbers::pi);
}

std::vector<Vec3d> shadow_on(const Vec3d& x, std::span<const Vec3d> source,
                             const Vec3d& ns, std::span<const Vec3d> blocker) {
    std::vector<Vec3d> out, tmp;
    shadow_into(x, source, ns, largest_extent(source), blocker, out, tmp);
    return out;
}

std::optional<double> hidden_form_factor(const Vec3d& x, const Vec3d& nx,
                                         std::span<const Vec3d> source, const Vec3d& ns,
                                         std::span<const std::vector<Vec3d>> blockers,
                                         int max_terms) {
    struct Shadow {
        std::vector<Vec3d> loop;
        Eigen::AlignedBox3d box;
        double area = 0.0;
    };
    thread_local std::vector<Shadow> shadows;
    thread_local std::vector<Vec3d> tmp;
    const double size = largest_extent(source);
    const double tolerance = 1e-9 * size;
    std::size_t count = 0;
    for (const std::vector<Vec3d>& b : blockers) {
        if (shadows.size() <= count) shadows.emplace_back();
        Shadow& s = shadows[count];
        shadow_into(x, source, ns, size, b, s.loop, tmp);
        if (s.loop.size() < 3) continue;
        const Vec3d n = newell_normal_d(s.loop);
        s.area = 0.5 * n.norm();
        if (!(s.area > 0.5 * tolerance * size)) continue;  // a sliver
        if (n.dot(ns) < 0.0) std::reverse(s.loop.begin(), s.loop.end());
        s.box.setEmpty();
        for (const Vec3d& p : s.loop) s.box.extend(p);
        s.box.min().array() -= tolerance;
        s.box.max().array() += tolerance;
        ++count;
    }
    // The union as disjoint pieces: each shadow less the ones before it that
    // it overlaps, largest first.
    std::sort(shadows.begin(), shadows.begin() + static_cast<std::ptrdiff_t>(count),
              [](const Shadow& a, const Shadow& b) { return a.area > b.area; });
    double hidden = 0.0;
    int terms = 0;
    std::vector<std::vector<Vec3d>> pieces, next;
    for (std::size_t k = 0; k < count; ++k) {
        pieces.assign(1, shadows[k].loop);
        for (std::size_t j = 0; j < k && !pieces.empty(); ++j) {
            if (!shadows[j].box.intersects(shadows[k].box)) continue;
            next.clear();
            for (const std::vector<Vec3d>& p : pieces)
                for (std::vector<Vec3d>& q :
                     subtract_convex_polygon(p, shadows[j].loop, ns, tolerance))
                    next.push_back(std::move(q));
            pieces.swap(next);
        }
        terms += static_cast<int>(pieces.size());
        if (terms > max_terms) return std::nullopt;
        for (const std::vector<Vec3d>& p : pieces)
            hidden += point_polygon_form_factor(x, nx, p);
    }
    return hidden;
}

std::optional<HiddenExchange> hidden_exchange(
    std::span<const Vec3d> a, std::span<const Vec3> a_samples, std::span<const Vec3d> b,
    double unoccluded, std::span<const std::vector<Vec3d>> blockers, int n,
    std::uint64_t seed, int max_terms) {
    const Vec3d na = newell_normal_d(a).normalized(),
                nb = newell_normal_d(b).normalized();
    thread_local std::vector<Vec3> points;
    thread_local std::vector<std::pair<double, double>> values;  // (H, F) per point
    points.resize(static_cast<std::size_t>(n));
    values.clear();
    std::uint64_t state = seed;
    const double shift_u = uniform_float(state), shift_v = uniform_float(state);
    polygon_sample_points(a_samples, n, shift_u, shift_v, points);
    double sum_h = 0.0, sum_f = 0.0;
    int shadowed = 0;
    for (const Vec3& p : points) {
        const Vec3d x = p.cast<double>();
        const std::optional<double> h =
            hidden_form_factor(x, na, b, nb, blockers, max_terms);
        if (!h) return std::nullopt;
        const double f = point_polygon_form_factor(x, na, b);
        if (*h > 0.0) ++shadowed;
        values.emplace_back(*h, f);
        sum_h += *h;
        sum_f += f;
    }
    HiddenExchange e;
    if (!(sum_f > 0.0)) return e;
    const double ratio = std::min(1.0, sum_h / sum_f);
    e.hidden = unoccluded * ratio;
    if (shadowed == 0) {
        const double p = 1.0 / (n + 2.0);
        e.error = unoccluded * std::sqrt(p * (1.0 - p) / n);
    } else if (n > 1) {
        double ss = 0.0;
        for (const auto& [h, f] : values) ss += (h - ratio * f) * (h - ratio * f);
        const double mean_f = sum_f / n;
        e.error = unoccluded * std::sqrt(ss / (n * (n - 1.0))) / mean_f;
    } else {
        e.error = e.hidden;
    }
    return e;
}

}  // namespace lcts
