#include "lcts/geometry/footprints.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include "lcts/geometry/polygon.h"

namespace lcts {

double contact_tolerance(const Geometry& geometry) {
    return 1e-6 *
           static_cast<double>(std::max(1e-30f, geometry.bounds().extent().maxCoeff()));
}

FootprintFinder::FootprintFinder(const Geometry& g, double tolerance)
    : m_geometry(g), m_tolerance(tolerance), m_box(g.bounds()), m_stamp(g.size(), 0) {
    // About eight primitives per cell.
    m_cells = std::clamp(static_cast<int>(std::cbrt(g.size() / 8.0)), 1, 64);
    m_grid.resize(static_cast<std::size_t>(m_cells) * m_cells * m_cells);
    for (std::uint32_t q = 0; q < g.size(); ++q) {
        const PrimType t = g.type(q);
        if (t == PrimType::Sphere || t == PrimType::Cone) continue;
        const Aabb b = g.bounds(q);
        for (int i = cell(b.lo.x(), 0); i <= cell(b.hi.x(), 0); ++i)
            for (int j = cell(b.lo.y(), 1); j <= cell(b.hi.y(), 1); ++j)
                for (int k = cell(b.lo.z(), 2); k <= cell(b.hi.z(), 2); ++k)
                    m_grid[(static_cast<std::size_t>(i) * m_cells + j) * m_cells + k]
                        .push_back(q);
    }
}

int FootprintFinder::cell(double x, int axis) const {
    const double size =
        std::max(static_cast<double>(m_box.hi[axis] - m_box.lo[axis]), 1e-30);
    const double c = (x - m_box.lo[axis]) / size * m_cells;
    // Clamped before the conversion: along an axis of a flat scene (size 1e-30)
    // a query box reaches far outside the range of int.
    return c >= 1.0 ? static_cast<int>(std::min(c, m_cells - 1.0)) : 0;
}

void FootprintFinder::collect(const Aabb& box, const Plane& plane,
                              std::vector<Edge>& edges) {
    const Geometry& g = m_geometry;
    const double tolerance = m_tolerance;
    auto height = [&](const Vec3& v) {
        return plane.normal.dot(v.cast<double>() - plane.origin);
    };
    for (int i = cell(box.lo.x(), 0); i <= cell(box.hi.x(), 0); ++i)
        for (int j = cell(box.lo.y(), 1); j <= cell(box.hi.y(), 1); ++j)
            for (int k = cell(box.lo.z(), 2); k <= cell(box.hi.z(), 2); ++k)
                for (std::uint32_t q :
                     m_grid[(static_cast<std::size_t>(i) * m_cells + j) * m_cells + k]) {
                    if (m_stamp[q] == m_query || q == plane.prim) continue;
                    m_stamp[q] = m_query;
                    // Its bounds must reach the plane and its front.
                    const Aabb b = g.bounds(q);
                    const Vec3d blo = b.lo.cast<double>(), bhi = b.hi.cast<double>();
                    Vec3d low, high;
                    for (int c = 0; c < 3; ++c) {
                        low[c] = plane.normal[c] >= 0.0 ? blo[c] : bhi[c];
                        high[c] = plane.normal[c] >= 0.0 ? bhi[c] : blo[c];
                    }
                    if (plane.normal.dot(low - plane.origin) > tolerance ||
                        plane.normal.dot(high - plane.origin) <= tolerance)
                        continue;
                    const std::vector<Vec3> v = vertex_loop(g, q);
                    if (v.size() < 3) continue;
                    bool behind = false, in_front = false;
                    for (const Vec3& p : v) {
                        const double h = height(p);
                        behind |= h < -tolerance;
                        in_front |= h > tolerance;
                    }
                    if (behind || !in_front) continue;
                    // Its bottom edges, the covered side on the left.
                    const Vec3d nq = newell_normal(v);
                    for (std::size_t e = 0; e < v.size(); ++e) {
                        const Vec3& a = v[e];
                        const Vec3& c = v[(e + 1) % v.size()];
                        if (std::abs(height(a)) > tolerance ||
                            std::abs(height(c)) > tolerance)
                            continue;
                        // Left of a→c about n is n × (c − a); the face hides its back.
                        const Vec3d left = plane.normal.cross((c - a).cast<double>());
                        if (left.dot(nq) < 0.0)
                            edges.push_back({a, c, q});
                        else
                            edges.push_back({c, a, q});
                    }
                }
}

std::vector<std::vector<Vec3>> FootprintFinder::resting_on(std::uint32_t prim) {
    const std::vector<Vec3> base = vertex_loop(m_geometry, prim);
    if (base.size() < 3) return {};
    std::vector<std::pair<std::uint32_t, std::vector<Vec3>>> loops;
    const Plane plane{newell_normal(base).normalized(), base[0].cast<double>(), prim};
    const Vec3 pad = Vec3::Constant(static_cast<float>(m_tolerance));
    auto around = [&](const Aabb& b) {
        Aabb out = b;
        out.lo -= pad;
        out.hi += pad;
        return out;
    };

    // Bottom edges of faces standing on the plane within the primitive's
    // bounds; chains follow their ends beyond them.
    ++m_query;
    std::vector<Edge> edges;
    collect(around(m_geometry.bounds(prim)), plane, edges);

    // Chain the edges into closed loops, end to start.
    const double tol2 = m_tolerance * m_tolerance;
    auto meets = [&](const Vec3& p, const Vec3& q) {
        return (p - q).cast<double>().squaredNorm() <= tol2;
    };
    // The edges' starts by cell of a grid four tolerances wide (hashed): the
    // starts that meet an end lie in the cells within the tolerance of it.
    const double cell_size = 4.0 * m_tolerance;
    auto cell_of = [&](double x) {
        return static_cast<std::int64_t>(
            std::clamp(std::floor(x / cell_size), -1e18, 1e18));
    };
    auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
        constexpr std::uint64_t kMask = (1u << 21) - 1;
        return (static_cast<std::uint64_t>(x) & kMask) << 42 |
               (static_cast<std::uint64_t>(y) & kMask) << 21 |
               (static_cast<std::uint64_t>(z) & kMask);
    };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> starts;
    std::size_t indexed = 0;
    auto index_new_edges = [&] {
        for (; indexed < edges.size(); ++indexed) {
            const Vec3& a = edges[indexed].a;
            starts[key(cell_of(a.x()), cell_of(a.y()), cell_of(a.z()))].push_back(
                indexed);
        }
    };
    // The first unused edge (by index) that starts where `end` is.
    auto continuation = [&](const Vec3& end) {
        index_new_edges();
        std::size_t best = edges.size();
        const double t = m_tolerance;
        for (std::int64_t x = cell_of(end.x() - t); x <= cell_of(end.x() + t); ++x)
            for (std::int64_t y = cell_of(end.y() - t); y <= cell_of(end.y() + t); ++y)
                for (std::int64_t z = cell_of(end.z() - t); z <= cell_of(end.z() + t);
                     ++z) {
                    const auto it = starts.find(key(x, y, z));
                    if (it == starts.end()) continue;
                    for (const std::size_t k : it->second)
                        if (k < best && !edges[k].used && meets(edges[k].a, end))
                            best = k;
                }
        return best;
    };
    for (std::size_t s = 0; s < edges.size(); ++s) {
        if (edges[s].used) continue;
        edges[s].used = true;
        std::vector<std::size_t> chain{s};
        bool closed = false;
        while (!closed) {
            const Vec3 end = edges[chain.back()].b;
            if (chain.size() > 2 && meets(end, edges[s].a)) {
                closed = true;
                break;
            }
            std::size_t next = continuation(end);
            if (next == edges.size()) {
                Aabb at;
                at.extend(end);
                collect(around(at), plane, edges);
                next = continuation(end);
            }
            if (next == edges.size()) break;
            edges[next].used = true;
            chain.push_back(next);
        }
        if (!closed) continue;
        std::vector<Vec3> loop;
        Vec3d twice_area = Vec3d::Zero();
        std::uint32_t least = edges[s].prim;
        for (std::size_t k : chain) {
            loop.push_back(edges[k].a);
            least = std::min(least, edges[k].prim);
        }
        for (std::size_t k = 0; k < loop.size(); ++k)
            twice_area +=
                loop[k].cast<double>().cross(loop[(k + 1) % loop.size()].cast<double>());
        // Counter-clockwise: covered inside. Clockwise: free space inside.
        if (twice_area.dot(plane.normal) > 0.0)
            loops.emplace_back(least, std::move(loop));
    }
    std::sort(loops.begin(), loops.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<std::vector<Vec3>> out;
    for (auto& l : loops) out.push_back(std::move(l.second));
    return out;
}

namespace {

// The two coordinate axes most nearly spanning the plane of unit `normal`.
std::pair<int, int> plane_axes(const Vec3d& normal) {
    int drop = 0;
    normal.cwiseAbs().maxCoeff(&drop);
    return {(drop + 1) % 3, (drop + 2) % 3};
}

// `loop` as convex pieces: itself when convex, else its ear-clipped triangles.
void append_convex(std::span<const Vec3> loop, const Vec3d& normal,
                   std::vector<std::vector<Vec3d>>& out) {
    std::vector<Vec3d> d;
    for (const Vec3& v : loop) d.push_back(v.cast<double>());
    if (loop.size() == 3 || is_convex_polygon(loop, normal, 1e-9)) {
        out.push_back(std::move(d));
        return;
    }
    const auto [axis_u, axis_v] = plane_axes(normal);
    for (const auto& t : triangulate_polygon(loop, axis_u, axis_v))
        out.push_back({d[t[0]], d[t[1]], d[t[2]]});
}

}  // namespace

std::vector<std::vector<Vec3d>> FootprintFinder::open_pieces(std::uint32_t prim) {
    const std::vector<Vec3> loop = vertex_loop(m_geometry, prim);
    if (loop.size() < 3) return {};
    const Vec3d normal = newell_normal(loop).normalized();
    std::vector<std::vector<Vec3d>> pieces;
    append_convex(loop, normal, pieces);
    std::vector<std::vector<Vec3d>> cuts;
    for (const std::vector<Vec3>& f : resting_on(prim)) append_convex(f, normal, cuts);
    if (cuts.empty()) return pieces;
    return subtract_convex_polygons(std::move(pieces), cuts, normal, m_tolerance);
}

}  // namespace lcts
