#include "lcts/geometry/polygon.h"

#include <Eigen/Core>
#include <algorithm>

namespace lcts {

std::vector<std::array<std::uint32_t, 3>> triangulate_polygon(std::span<const Vec3> verts,
                                                              int axis_u, int axis_v) {
    std::vector<std::array<std::uint32_t, 3>> out;
    const std::size_t n = verts.size();
    if (n < 3) return out;
    std::vector<Eigen::Vector2d> p(n);
    for (std::size_t i = 0; i < n; ++i)
        p[i] = Eigen::Vector2d(verts[i][axis_u], verts[i][axis_v]);
    // Orientation of the loop (shoelace), so that "convex" means cross > 0.
    double area2 = 0.0;
    for (std::size_t i = 0, j = n - 1; i < n; j = i++)
        area2 += p[j].x() * p[i].y() - p[i].x() * p[j].y();
    const double orient = area2 >= 0.0 ? 1.0 : -1.0;
    auto cross = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        return orient * ((p[b].x() - p[a].x()) * (p[c].y() - p[b].y()) -
                         (p[b].y() - p[a].y()) * (p[c].x() - p[b].x()));
    };
    auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        if (cross(a, b, c) > 0.0) out.push_back({a, b, c});
    };
    // Closed test: q inside or on the boundary of the convex triangle (a, b, c).
    auto inside = [&](std::uint32_t q, std::uint32_t a, std::uint32_t b,
                      std::uint32_t c) {
        return cross(a, b, q) >= 0.0 && cross(b, c, q) >= 0.0 && cross(c, a, q) >= 0.0;
    };

    std::vector<std::uint32_t> ring(n);
    for (std::uint32_t i = 0; i < n; ++i) ring[i] = i;
    std::size_t k = 0;       // where the ear search continues
    std::size_t misses = 0;  // vertices tested since the last ear
    while (ring.size() > 3) {
        const std::size_t m = ring.size();
        k %= m;
        const std::uint32_t a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
        bool ear = cross(a, b, c) > 0.0;
        // An ear holds no other vertex of the remaining loop; only reflex or flat
        // vertices can lie inside, but testing all is simple and n is small.
        for (std::size_t j = 0; ear && j < m; ++j) {
            const std::uint32_t q = ring[j];
            if (q == a || q == b || q == c) continue;
            if (p[q] == p[a] || p[q] == p[b] || p[q] == p[c]) continue;
            if (inside(q, a, b, c)) ear = false;
        }
        if (!ear && ++misses <= m) {
            ++k;
            continue;
        }
        // An ear, or no ear left (rounding or degenerate input): clip anyway so
        // that the loop always terminates; flat ears are dropped by emit().
        emit(a, b, c);
        ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(k));
        misses = 0;
    }
    emit(ring[0], ring[1], ring[2]);
    return out;
}

bool is_convex_polygon(std::span<const Vec3> verts, const Vec3d& normal,
                       double tolerance) {
    const std::size_t n = verts.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3d a = verts[i].cast<double>();
        const Vec3d b = verts[(i + 1) % n].cast<double>();
        const Vec3d c = verts[(i + 2) % n].cast<double>();
        const Vec3d e0 = b - a, e1 = c - b;
        if (e0.cross(e1).dot(normal) < -tolerance * e0.norm() * e1.norm() * normal.norm())
            return false;
    }
    return true;
}

namespace {

// The union of convex loops `a` and `b` when they share a whole edge (a's edge
// i→i+1 is b's edge j+1→j) and the union is convex, without the vertices it
// leaves collinear; empty otherwise.
std::vector<Vec3d> convex_union(const std::vector<Vec3d>& a, const std::vector<Vec3d>& b,
                                const Vec3d& normal, double tolerance) {
    const double tol2 = tolerance * tolerance;
    const std::size_t n = a.size(), m = b.size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j < m; ++j) {
            if ((a[(i + 1) % n] - b[j]).squaredNorm() > tol2 ||
                (a[i] - b[(j + 1) % m]).squaredNorm() > tol2)
                continue;
            // a from i+1 round to i, then b from j+2 round to j−1.
            std::vector<Vec3d> loop;
            for (std::size_t k = 1; k <= n; ++k) loop.push_back(a[(i + k) % n]);
            for (std::size_t k = 2; k < m; ++k) loop.push_back(b[(j + k) % m]);
            // Drop corners on the line of their neighbours; refuse a reflex one.
            std::vector<Vec3d> kept;
            const std::size_t len = loop.size();
            for (std::size_t k = 0; k < len; ++k) {
                const Vec3d& prev = loop[(k + len - 1) % len];
                const Vec3d& next = loop[(k + 1) % len];
                const Vec3d chord = next - prev;
                const double turn = chord.cross(loop[k] - prev).dot(normal);
                // The corner's distance beyond the chord between its
                // neighbours: positive where convex, negative where reflex.
                const double height = -turn / std::max(chord.norm(), 1e-300);
                if (height < -tolerance) return {};
                if (height > tolerance) kept.push_back(loop[k]);
            }
            if (kept.size() < 3) return {};
            return kept;
        }
    }
    return {};
}

}  // namespace

std::vector<std::vector<Vec3d>> merge_convex_pieces(
    std::vector<std::vector<Vec3d>> pieces, const Vec3d& normal, double tolerance) {
    for (bool merged = true; merged;) {
        merged = false;
        for (std::size_t a = 0; a < pieces.size(); ++a) {
            for (std::size_t b = a + 1; b < pieces.size(); ++b) {
                std::vector<Vec3d> u =
                    convex_union(pieces[a], pieces[b], normal, tolerance);
                if (u.empty()) continue;
                pieces[a] = std::move(u);
                pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(b));
                b = a;  // look again at every piece against the grown one
                merged = true;
            }
        }
    }
    return pieces;
}

std::vector<Vec3> vertex_loop(const Geometry& geometry, std::uint32_t prim) {
    switch (geometry.type(prim)) {
        case PrimType::Triangle: {
            const Triangle& t = geometry.triangle(prim);
            return {t.v0, t.v0 + t.e1, t.v0 + t.e2};
        }
        case PrimType::Sphere:
        case PrimType::Cone:
            return {};
        default: {
            const std::span<const Vec3> v = geometry.polygon_vertices(prim);
            return {v.begin(), v.end()};
        }
    }
}

bool is_convex_primitive(const Geometry& geometry, std::uint32_t prim) {
    switch (geometry.type(prim)) {
        case PrimType::Sphere:
        case PrimType::Triangle:
            return true;
        case PrimType::Cone:
            return false;
        case PrimType::Polygon:
        case PrimType::Patch: {
            // Every corner turns the same way in the polygon's projection plane.
            const Polygon& poly = geometry.polygon(prim);
            const auto v = geometry.polygon_vertices(prim);
            const int u = poly.axis_u, w = poly.axis_v;
            const std::size_t n = v.size();
            int sign = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const Vec3& a = v[i];
                const Vec3& b = v[(i + 1) % n];
                const Vec3& c = v[(i + 2) % n];
                const double cr = (double(b[u]) - a[u]) * (double(c[w]) - b[w]) -
                                  (double(b[w]) - a[w]) * (double(c[u]) - b[u]);
                const int s = cr > 0 ? 1 : (cr < 0 ? -1 : 0);
                if (s == 0) continue;
                if (sign == 0) sign = s;
                if (s != sign) return false;
            }
            return true;
        }
    }
    return false;
}


namespace {

// Signed area of a planar loop about unit `normal`.
double signed_area(std::span<const Vec3d> loop, const Vec3d& normal) {
    Vec3d n = Vec3d::Zero();
    for (std::size_t i = 0; i < loop.size(); ++i)
        n += loop[i].cross(loop[(i + 1) % loop.size()]);
    return 0.5 * n.dot(normal);
}

// True when no part of `loop` is wider than `tolerance`: area at most
// tolerance × its longest edge.
bool thin(std::span<const Vec3d> loop, const Vec3d& normal, double tolerance) {
    if (loop.size() < 3) return true;
    double longest = 0.0;
    for (std::size_t i = 0; i < loop.size(); ++i)
        longest = std::max(longest, (loop[(i + 1) % loop.size()] - loop[i]).norm());
    return signed_area(loop, normal) <= tolerance * longest;
}

// The parts of convex `loop` on each side of the line through `a` with
// in-plane unit normal `side` (inside: (x − a)·side > 0). Vertices within
// `tolerance` of the line go to both parts.
void split_by_line(std::span<const Vec3d> loop, const Vec3d& a, const Vec3d& side,
                   double tolerance, std::vector<Vec3d>& in, std::vector<Vec3d>& out) {
    in.clear();
    out.clear();
    const std::size_t n = loop.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3d& p = loop[i];
        const Vec3d& q = loop[(i + 1) % n];
        const double dp = (p - a).dot(side), dq = (q - a).dot(side);
        if (dp >= -tolerance) in.push_back(p);
        if (dp <= tolerance) out.push_back(p);
        // A crossing strictly from one side to the other adds the crossing
        // point to both parts.
        if ((dp > tolerance && dq < -tolerance) || (dp < -tolerance && dq > tolerance)) {
            const Vec3d x = p + (dp / (dp - dq)) * (q - p);
            in.push_back(x);
            out.push_back(x);
        }
    }
}

// Removes corners within `tolerance` of the line through their neighbours
// (repeated and collinear vertices).
void drop_flat_corners(std::vector<Vec3d>& loop, double tolerance) {
    bool changed = true;
    while (changed && loop.size() >= 3) {
        changed = false;
        const std::size_t n = loop.size();
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3d& p = loop[(i + n - 1) % n];
            const Vec3d& q = loop[(i + 1) % n];
            const Vec3d d = q - p;
            const double len = d.norm();
            const double off = len > 0.0 ? d.cross(loop[i] - p).norm() / len
                                         : (loop[i] - p).norm();
            if (off <= tolerance) {
                loop.erase(loop.begin() + static_cast<std::ptrdiff_t>(i));
                changed = true;
                break;
            }
        }
    }
}

}  // namespace

std::vector<std::vector<Vec3d>> subtract_convex_polygon(std::span<const Vec3d> poly,
                                                        std::span<const Vec3d> cut_loop,
                                                        const Vec3d& normal,
                                                        double tolerance) {
    const std::vector<Vec3d> whole(poly.begin(), poly.end());
    // The cut's corners, each within `tolerance` of the one before it left out.
    std::vector<Vec3d> corners;
    for (const Vec3d& v : cut_loop)
        if (corners.empty() || (v - corners.back()).norm() > tolerance)
            corners.push_back(v);
    while (corners.size() > 1 && (corners.front() - corners.back()).norm() <= tolerance)
        corners.pop_back();
    const std::size_t m = corners.size();
    if (m < 3) return {whole};
    const std::span<const Vec3d> cut = corners;
    // In-plane inward normals of the cut's edges.
    std::vector<Vec3d> sides(m);
    for (std::size_t i = 0; i < m; ++i) {
        const Vec3d s = normal.cross(cut[(i + 1) % m] - cut[i]);
        const double len = s.norm();
        if (!(len > 0.0)) return {whole};
        sides[i] = s / len;
    }
    // Nothing to remove unless poly overlaps the cut shrunk by the tolerance.
    std::vector<Vec3d> rest = whole, in, out;
    for (std::size_t i = 0; i < m && rest.size() >= 3; ++i) {
        split_by_line(rest, cut[i] + tolerance * sides[i], sides[i], 0.0, in, out);
        rest.swap(in);
    }
    if (rest.size() < 3 || !(signed_area(rest, normal) > 0.0)) return {whole};
    // Peel the outside of each edge line off what is left.
    std::vector<std::vector<Vec3d>> pieces;
    rest = whole;
    for (std::size_t i = 0; i < m; ++i) {
        split_by_line(rest, cut[i], sides[i], tolerance, in, out);
        drop_flat_corners(out, tolerance);
        if (!thin(out, normal, tolerance)) pieces.push_back(out);
        rest.swap(in);
        if (thin(rest, normal, tolerance)) break;
    }
    return pieces;
}

std::vector<std::vector<Vec3d>> subtract_convex_polygons(
    std::vector<std::vector<Vec3d>> pieces, std::span<const std::vector<Vec3d>> cuts,
    const Vec3d& normal, double tolerance) {
    if (pieces.empty() || cuts.empty()) return pieces;
    // A piece whose box misses a cut's box keeps its shape (the overlap test of
    // subtract_convex_polygon would find nothing to remove), so each cut is
    // applied only to the pieces whose boxes a grid finds near it. The pieces
    // form a list in the order of cutting every piece by every cut in turn: a
    // piece cut in two or more is replaced in place by its parts, in order.
    constexpr std::size_t kNone = static_cast<std::size_t>(-1);
    struct Piece {
        std::vector<Vec3d> loop;
        Eigen::AlignedBox3d box;
        std::size_t next;          // the following piece, kNone at the end
        std::size_t seen = kNone;  // the last cut that looked at it
        bool alive = true;
    };
    const auto box_of = [](std::span<const Vec3d> loop) {
        Eigen::AlignedBox3d b;
        for (const Vec3d& v : loop) b.extend(v);
        return b;
    };
    std::vector<Piece> list;
    Eigen::AlignedBox3d all;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        list.push_back({std::move(pieces[k]), {}, k + 1 < pieces.size() ? k + 1 : kNone});
        list.back().box = box_of(list.back().loop);
        all.extend(list.back().box);
    }
    // The grid: about one cell per cut, over the two axes other than the one
    // the pieces extend least along.
    const Vec3d extent = all.sizes();
    int thin_axis = 0;
    extent.minCoeff(&thin_axis);
    const int axis_u = (thin_axis + 1) % 3, axis_v = (thin_axis + 2) % 3;
    const int n =
        std::clamp(static_cast<int>(std::sqrt(static_cast<double>(cuts.size()))), 1, 512);
    const auto cell = [&](double x, int axis) {
        const double size = extent[axis];
        const double c = size > 0.0 ? (x - all.min()[axis]) / size * n : 0.0;
        if (!(c > 0.0)) return 0;
        return c < n - 1 ? static_cast<int>(c) : n - 1;
    };
    std::vector<std::vector<std::size_t>> grid(static_cast<std::size_t>(n) * n);
    const auto insert = [&](std::size_t id) {
        const Eigen::AlignedBox3d& b = list[id].box;
        for (int v = cell(b.min()[axis_v], axis_v); v <= cell(b.max()[axis_v], axis_v);
             ++v)
            for (int u = cell(b.min()[axis_u], axis_u);
                 u <= cell(b.max()[axis_u], axis_u); ++u)
                grid[static_cast<std::size_t>(v) * n + u].push_back(id);
    };
    for (std::size_t k = 0; k < list.size(); ++k) insert(k);

    std::vector<std::size_t> near;
    for (std::size_t c = 0; c < cuts.size(); ++c) {
        // Padded by the tolerance: a cut in the pieces' plane may lie off it by
        // rounding, its box beside theirs along the plane's normal.
        Eigen::AlignedBox3d cut_box = box_of(cuts[c]);
        cut_box.min().array() -= tolerance;
        cut_box.max().array() += tolerance;
        near.clear();
        for (int v = cell(cut_box.min()[axis_v], axis_v);
             v <= cell(cut_box.max()[axis_v], axis_v); ++v)
            for (int u = cell(cut_box.min()[axis_u], axis_u);
                 u <= cell(cut_box.max()[axis_u], axis_u); ++u)
                for (const std::size_t id : grid[static_cast<std::size_t>(v) * n + u]) {
                    Piece& p = list[id];
                    if (p.seen == c || !p.alive) continue;
                    p.seen = c;
                    if (p.box.intersects(cut_box)) near.push_back(id);
                }
        for (const std::size_t id : near) {
            std::vector<std::vector<Vec3d>> parts =
                subtract_convex_polygon(list[id].loop, cuts[c], normal, tolerance);
            if (parts.empty()) {
                list[id].alive = false;
                continue;
            }
            // The first part takes the piece's place (its box only shrinks, so
            // its grid cells still cover it); the others follow it.
            std::size_t at = id;
            for (std::size_t i = 0; i < parts.size(); ++i) {
                Eigen::AlignedBox3d box = box_of(parts[i]);
                if (i == 0) {
                    list[id].loop = std::move(parts[0]);
                    list[id].box = box;
                    continue;
                }
                list.push_back({std::move(parts[i]), box, list[at].next, c});
                const std::size_t added = list.size() - 1;
                list[at].next = added;
                at = added;
                insert(added);
            }
        }
    }
    std::vector<std::vector<Vec3d>> out;
    for (std::size_t id = 0; id != kNone; id = list[id].next)
        if (list[id].alive) out.push_back(std::move(list[id].loop));
    return out;
}

void clip_polygon_front(std::span<const Vec3d> poly, const Vec3d& n, const Vec3d& o,
                        std::vector<Vec3d>& out) {
    out.clear();
    const std::size_t m = poly.size();
    for (std::size_t i = 0; i < m; ++i) {
        const Vec3d& p = poly[i];
        const Vec3d& q = poly[(i + 1) % m];
        const double dp = n.dot(p - o), dq = n.dot(q - o);
        if (dp >= 0.0) out.push_back(p);
        if ((dp > 0.0 && dq < 0.0) || (dp < 0.0 && dq > 0.0))
            out.push_back(p + (dp / (dp - dq)) * (q - p));
    }
}

}  // namespace lcts
