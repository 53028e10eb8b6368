#include "lcts/visibility/oracle.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "lcts/visibility/embree_oracle.h"
#include "lcts/visibility/hlcts_oracle.h"
#include "lcts/visibility/kd_oracle.h"
#include "lcts/visibility/shaft_oracle.h"

namespace lcts {

std::string_view method_name(VisibilityMethod method) {
    return name_in(kVisibilityMethodNames, method);
}

std::optional<VisibilityMethod> parse_method(std::string_view name) {
    return parse_in(kVisibilityMethodNames, name);
}

std::unique_ptr<VisibilityOracle> make_visibility_oracle(VisibilityMethod method,
                                                         const Geometry& geometry,
                                                         const KdTree* tree) {
    switch (method) {
        case VisibilityMethod::Kd:
            if (tree != nullptr) return std::make_unique<KdOracle>(*tree);
            return std::make_unique<KdOracle>(geometry);
        case VisibilityMethod::Embree:
            return std::make_unique<EmbreeOracle>(geometry);
        case VisibilityMethod::Rope:
        case VisibilityMethod::Shaft:
        case VisibilityMethod::Hlcts:
            if (tree == nullptr)
                throw std::invalid_argument(
                    "make_visibility_oracle: this method needs a kd-tree");
            if (method == VisibilityMethod::Rope)
                return std::make_unique<KdOracle>(*tree, KdTraversal::Ropes);
            if (method == VisibilityMethod::Hlcts)
                return std::make_unique<HlctsOracle>(*tree);
            return std::make_unique<ShaftOracle>(*tree, ShaftKind::Polygon);
    }
    throw std::invalid_argument("make_visibility_oracle: unknown method");
}

void polygon_sample_points(std::span<const Vec3> vertices, std::uint64_t seed,
                           std::span<Vec3> out) {
    const std::size_t n = out.size(), m = vertices.size();
    if (n == 0) return;
    constexpr double kPhi = 0.6180339887498949;  // golden ratio − 1
    constexpr double kBelowOne = 0.99999994;     // largest float below 1
    std::uint64_t state = seed;
    const double shift_x = uniform_float(state), shift_y = uniform_float(state);
    // Fan triangles (v0, v_k, v_k+1) and their areas, in double: a float cross
    // product overflows for scenes of large coordinates.
    const Vec3d v0 = vertices[0].cast<double>();
    thread_local std::vector<double> area;
    area.assign(m - 1, 0.0);
    double total = 0.0;
    for (std::size_t k = 1; k + 1 < m; ++k) {
        const Vec3d a = vertices[k].cast<double>() - v0;
        const Vec3d b = vertices[k + 1].cast<double>() - v0;
        area[k] = a.cross(b).norm();
        total += area[k];
    }
    auto frac = [](double x) { return x - std::floor(x); };
    for (std::size_t i = 0; i < n; ++i) {
        const double di = static_cast<double>(i);
        double x =
            std::min(frac((di + 0.5) / static_cast<double>(n) + shift_x), kBelowOne);
        const double y = std::min(frac(di * kPhi + shift_y), kBelowOne);
        // Choose the fan triangle by area and rescale x within it.
        std::size_t k = 1;
        if (m > 3) {
            const double target = x * total;
            double acc = 0.0;
            for (; k + 2 < m; ++k) {
                if (acc + area[k] > target) break;
                acc += area[k];
            }
            x = area[k] > 0.0 ? std::clamp((target - acc) / area[k], 0.0, 1.0) : 0.5;
        }
        // Uniform point in the triangle (v0, v_k, v_k+1).
        const double s = std::sqrt(x);
        const Vec3d a = vertices[k].cast<double>(), b = vertices[k + 1].cast<double>();
        out[i] = ((1.0 - s) * v0 + s * ((1.0 - y) * a + y * b)).cast<float>();
    }
}

Vec3d polygon_unit_normal(std::span<const Vec3> vertices) {
    const Vec3d n = newell_normal(vertices);
    const double len = n.norm();
    return len > 0.0 ? Vec3d(n / len) : Vec3d::Zero();
}

SampledPolygon::SampledPolygon(std::span<const Vec3> vertices_, std::uint32_t prim_,
                               int n, std::uint64_t seed)
    : vertices(vertices_.begin(), vertices_.end()),
      samples(static_cast<std::size_t>(std::max(0, n))),
      prim(prim_),
      normal(polygon_unit_normal(vertices_)) {
    polygon_sample_points(vertices, seed, samples);
}

void link_segments(const LinkPolygon& receiver, const LinkPolygon& source, int n,
                   std::span<Ray> out) {
    if (n <= 0) return;
    // Multiplier p coprime to n, near 0.38·n, decorrelates the pairing.
    const auto un = static_cast<std::uint64_t>(n);
    std::uint64_t p = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.382 * n));
    while (std::gcd(p, un) != 1) ++p;
    for (std::uint64_t i = 0; i < un; ++i) {
        const Vec3& a = receiver.samples[i];
        const Vec3& b = source.samples[(i * p) % un];
        out[i] = Ray{a, b - a, 0.0f, 1.0f};
    }
}

void segment_weights(const LinkPolygon& receiver, const LinkPolygon& source,
                     std::span<const Ray> segments, std::span<double> weight) {
    const Vec3d& nr = receiver.normal;
    const Vec3d& ns = source.normal;
    for (std::size_t i = 0; i < segments.size(); ++i) {
        const Vec3d d = segments[i].dir.cast<double>();  // receiver → source
        const double cr = nr.dot(d), cs = -ns.dot(d), r2 = d.squaredNorm();
        weight[i] = cr > 0.0 && cs > 0.0 && r2 > 0.0 ? cr * cs / (r2 * r2) : 0.0;
    }
}

float weighted_visibility(std::span<const double> weight,
                          std::span<const std::uint8_t> blocked) {
    double total = 0.0, open = 0.0;
    std::size_t unblocked = 0;
    for (std::size_t i = 0; i < weight.size(); ++i) {
        total += weight[i];
        if (blocked[i] == 0) {
            open += weight[i];
            ++unblocked;
        }
    }
    if (total > 0.0) return static_cast<float>(open / total);
    if (weight.empty()) return 1.0f;
    return static_cast<float>(unblocked) / static_cast<float>(weight.size());
}

LinkSamples link_samples(const VisibilityQuery& q) {
    thread_local std::vector<Ray> segments;
    thread_local std::vector<double> weight;
    thread_local std::vector<std::uint8_t> blocked;
    const auto n = static_cast<std::size_t>(std::max(0, q.samples));
    segments.resize(n);
    weight.resize(n);
    blocked.assign(n, 0);
    link_segments(q.receiver, q.source, q.samples, segments);
    segment_weights(q.receiver, q.source, segments, weight);
    return {segments, weight, blocked};
}

}  // namespace lcts
