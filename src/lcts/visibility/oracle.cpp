#include "lcts/visibility/oracle.h"

#include <algorithm>
#include <array>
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

namespace {

// A kd-based oracle together with the kd-tree it was made over, which it owns.
class OracleWithTree final : public VisibilityOracle {
  public:
    OracleWithTree(std::unique_ptr<KdTree> tree, VisibilityMethod method)
        : m_tree(std::move(tree)),
          m_oracle(make_visibility_oracle(method, m_tree->geometry(), m_tree.get())) {}

    VisibilityMethod method() const override { return m_oracle->method(); }
    VisibilityAnswer query(const VisibilityQuery& q,
                           OracleCounters& counters) const override {
        return m_oracle->query(q, counters);
    }
    void query_volumes(const VolumeQuery& q, std::span<std::uint8_t> blocked,
                       OracleCounters& counters) const override {
        m_oracle->query_volumes(q, blocked, counters);
    }
    std::optional<OracleDetail> describe(const OracleState* state) const override {
        return m_oracle->describe(state);
    }

  private:
    std::unique_ptr<KdTree> m_tree;
    std::unique_ptr<VisibilityOracle> m_oracle;
};

}  // namespace

std::unique_ptr<VisibilityOracle> make_visibility_oracle(VisibilityMethod method,
                                                         const Geometry& geometry,
                                                         const KdTree* tree) {
    if (method == VisibilityMethod::Embree)
        return std::make_unique<EmbreeOracle>(geometry);
    if (tree == nullptr)
        return std::make_unique<OracleWithTree>(
            std::make_unique<KdTree>(geometry, KdBuildParams::standard()), method);
    switch (method) {
        case VisibilityMethod::Kd:
            return std::make_unique<KdOracle>(*tree);
        case VisibilityMethod::Rope:
            return std::make_unique<KdOracle>(*tree, KdTraversal::Ropes);
        case VisibilityMethod::Hlcts:
            return std::make_unique<HlctsOracle>(*tree);
        case VisibilityMethod::Shaft:
            return std::make_unique<ShaftOracle>(*tree, ShaftKind::Polygon);
        case VisibilityMethod::Embree:
            break;
    }
    throw std::invalid_argument("make_visibility_oracle: unknown method");
}

namespace {

// Uniform points of one convex polygon by area, its fan triangles (v0, v_k,
// v_k+1) and their areas computed once, in double: a float cross product
// overflows for scenes of large coordinates, and per-point recomputation was
// most of a link's fixed cost.
class FanSampler {
  public:
    explicit FanSampler(std::span<const Vec3> vertices) : m_vertices(vertices) {
        const Vec3d v0 = vertices[0].cast<double>();
        const std::size_t n = vertices.size();
        if (n > m_small.size()) m_large.resize(n);
        m_area = n > m_small.size() ? m_large.data() : m_small.data();
        for (std::size_t k = 1; k + 1 < n; ++k) {
            m_area[k] = (vertices[k].cast<double>() - v0)
                            .cross(vertices[k + 1].cast<double>() - v0)
                            .norm();
            m_total += m_area[k];
        }
    }

    // The point at unit-square coordinates (u, v) in [0,1)²: u picks a fan
    // triangle by area and is rescaled, then (u', v) map uniformly onto it.
    Vec3 point(double u, double v) const {
        const std::size_t n = m_vertices.size();
        std::size_t k = 1;
        if (n > 3) {
            const double target = u * m_total;
            double acc = 0.0;
            for (; k + 2 < n; ++k) {
                if (acc + m_area[k] > target) break;
                acc += m_area[k];
            }
            u = m_area[k] > 0.0 ? std::clamp((target - acc) / m_area[k], 0.0, 1.0) : 0.5;
        }
        const double s = std::sqrt(u);
        const Vec3d v0 = m_vertices[0].cast<double>();
        const Vec3d a = m_vertices[k].cast<double>(),
                    b = m_vertices[k + 1].cast<double>();
        return ((1.0 - s) * v0 + s * ((1.0 - v) * a + v * b)).cast<float>();
    }

  private:
    std::span<const Vec3> m_vertices;
    // m_area[k]: twice the area of fan triangle k; inline for small polygons.
    std::array<double, 16> m_small;
    std::vector<double> m_large;
    double* m_area = nullptr;
    double m_total = 0.0;
};

}  // namespace

Vec3 sample_convex_polygon(std::span<const Vec3> vertices, float u, float v) {
    return FanSampler(vertices).point(u, v);
}

void polygon_sample_points(std::span<const Vec3> vertices, int n, double shift_u,
                           double shift_v, std::span<Vec3> out) {
    constexpr double kPhi = 0.6180339887498949;  // golden ratio − 1
    auto frac = [](double x) { return static_cast<float>(x - std::floor(x)); };
    const FanSampler sampler(vertices);
    for (int i = 0; i < n; ++i) {
        const double di = static_cast<double>(i);
        out[static_cast<std::size_t>(i)] =
            sampler.point(std::min(frac((di + 0.5) / n + shift_u), 0.99999994f),
                          std::min(frac(di * kPhi + shift_v), 0.99999994f));
    }
}

void link_segments(const LinkPolygon& receiver, const LinkPolygon& source, int n,
                   std::uint64_t seed, std::span<Ray> out) {
    if (n <= 0) return;
    std::uint64_t state = seed;
    const double shift[4] = {uniform_float(state), uniform_float(state),
                             uniform_float(state), uniform_float(state)};
    thread_local std::vector<Vec3> r, s;
    const auto un = static_cast<std::uint64_t>(n);
    r.resize(un);
    s.resize(un);
    polygon_sample_points(receiver.vertices, n, shift[0], shift[1], r);
    polygon_sample_points(source.vertices, n, shift[2], shift[3], s);
    // Multiplier p coprime to n, near 0.38·n, decorrelates the pairing.
    std::uint64_t p = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.382 * n));
    while (std::gcd(p, un) != 1) ++p;
    for (std::uint64_t i = 0; i < un; ++i)
        out[i] = Ray{r[i], s[(i * p) % un] - r[i], 0.0f, 1.0f};
}

void segment_weights(const LinkPolygon& receiver, const LinkPolygon& source,
                     std::span<const Ray> segments, std::span<double> weight) {
    const Vec3d nr = newell_normal(receiver.vertices).normalized();
    const Vec3d ns = newell_normal(source.vertices).normalized();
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

VisibilityAnswer visibility_from_samples(const VisibilityQuery& q,
                                         std::span<const double> weight,
                                         std::span<const std::uint8_t> blocked) {
    if (!q.blocked_out.empty())
        std::copy(blocked.begin(), blocked.end(), q.blocked_out.begin());
    double sw = 0.0, sw2 = 0.0;
    for (const double w : weight) {
        sw += w;
        sw2 += w * w;
    }
    VisibilityAnswer a;
    a.visibility = weighted_visibility(weight, blocked);
    a.effective_samples = sw2 > 0.0 ? sw * sw / sw2 : static_cast<double>(weight.size());
    return a;
}

IgnorePrims ignored_by_all(const VolumeQuery& q) {
    if (q.ignore.empty()) return {};
    std::array<std::uint32_t, 4> ids = q.ignore[0].ids();
    for (std::uint32_t& id : ids)
        if (!std::all_of(q.ignore.begin(), q.ignore.end(),
                         [&](const IgnorePrims& i) { return i.contains(id); }))
            id = kNoPrimitive;
    return {ids[0], ids[1], ids[2], ids[3]};
}

void trace_volume_segments(const KdTree& tree, const VolumeQuery& q,
                           std::span<std::uint8_t> blocked, OracleCounters& counters) {
    cast_volume_segments(
        q, blocked, counters,
        [&](const Ray& ray, const IgnorePrims& ignore, TraversalCounters& tc) {
            return any_hit(tree, ray, tc, ignore);
        });
}

LinkSamples link_samples(const VisibilityQuery& q) {
    thread_local std::vector<Ray> segments;
    thread_local std::vector<double> weight;
    thread_local std::vector<std::uint8_t> blocked;
    const auto n = static_cast<std::size_t>(std::max(0, q.samples));
    segments.resize(n);
    weight.resize(n);
    blocked.assign(n, 0);
    link_segments(q.receiver, q.source, q.samples, q.seed, segments);
    segment_weights(q.receiver, q.source, segments, weight);
    return {segments, weight, blocked};
}

}  // namespace lcts
