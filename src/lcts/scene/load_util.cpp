#include "lcts/scene/load_util.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <iterator>
#include <sstream>

#include "lcts/geometry/polygon.h"

namespace lcts::detail {

NumberStatus parse_float(std::string_view token, float& out) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    if (token.empty() || token.front() == '+') return NumberStatus::NotNumber;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, out);
    if (ptr != end) return NumberStatus::NotNumber;
    if (ec == std::errc::result_out_of_range) {
        // Underflow to a denormal or zero is harmless; overflow is not.
        double d = 0.0;
        const auto [p2, ec2] = std::from_chars(token.data(), end, d);
        if (p2 == end && ec2 == std::errc() && std::abs(d) < 1.0) {
            out = static_cast<float>(d);
            return NumberStatus::Ok;
        }
        return NumberStatus::NotFinite;
    }
    if (ec != std::errc()) return NumberStatus::NotNumber;
    return std::isfinite(out) ? NumberStatus::Ok : NumberStatus::NotFinite;
}

NumberStatus parse_int(std::string_view token, long long& out) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    if (token.empty() || token.front() == '+') return NumberStatus::NotNumber;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, out);
    if (ptr != end || ec != std::errc()) return NumberStatus::NotNumber;
    constexpr long long kLimit = 1LL << 62;
    if (out > kLimit || out < -kLimit) return NumberStatus::NotNumber;
    return NumberStatus::Ok;
}

std::string read_all(std::istream& in, const std::string& name) {
    std::string text{std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>()};
    if (in.bad()) throw InputError(name, 0, "read error");
    return text;
}

Material default_material() {
    Material m;
    m.name = "default";
    m.color = Vec3::Constant(0.75f);
    m.reflectance = Vec3::Constant(0.75f);
    m.emission = Vec3::Zero();
    return m;
}

FaceOutcome clean_polygon(std::vector<Vec3>& verts, std::vector<Vec3>* normals,
                          const std::string& file, int line, const std::string& what,
                          const LoadOptions& options, LoadRepairs& repairs,
                          std::vector<std::array<std::uint32_t, 3>>& triangles) {
    // Drop consecutive duplicates, including the closing vertex.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < verts.size(); ++i) {
        if (kept > 0 && verts[i] == verts[kept - 1]) continue;
        verts[kept] = verts[i];
        if (normals) (*normals)[kept] = (*normals)[i];
        ++kept;
    }
    while (kept > 1 && verts[kept - 1] == verts[0]) --kept;
    repairs.merged_vertices += verts.size() - kept;
    verts.resize(kept);
    if (normals) normals->resize(kept);
    for (const Vec3& v : verts) check_coordinates(v, file, line, what);
    if (normals) {
        for (const Vec3& vn : *normals)
            if (!(vn.squaredNorm() > 0.0f))
                throw InputError(file, line,
                                 what + " has a vertex normal of zero length");
    }
    if (kept < 3) {
        if (!options.repair)
            throw InputError(file, line,
                             what + " has fewer than 3 distinct vertices (" +
                                 std::to_string(kept) + ")");
        ++repairs.degenerate_faces;
        return FaceOutcome::Dropped;
    }

    // Size, Newell normal and planarity in double precision.
    Aabb box;
    for (const Vec3& v : verts) box.extend(v);
    const double size = static_cast<double>(box.extent().maxCoeff());
    const Vec3d n = newell_normal(verts);
    const double len = n.norm();
    if (!(len > 1e-10 * size * size)) {
        if (!options.repair)
            throw InputError(file, line, what + " is degenerate (zero area)");
        ++repairs.degenerate_faces;
        return FaceOutcome::Dropped;
    }
    const Vec3d unit = n / len;
    Vec3d centroid = Vec3d::Zero();
    for (const Vec3& v : verts) centroid += v.cast<double>();
    centroid /= static_cast<double>(kept);
    double max_dist = 0.0;
    for (const Vec3& v : verts)
        max_dist = std::max(max_dist, std::abs(unit.dot(v.cast<double>() - centroid)));
    if (max_dist <= 1e-3 * size) return FaceOutcome::Whole;
    const std::string not_planar = what + " is not planar (a vertex lies " +
                                   std::to_string(max_dist) +
                                   " from its plane, tolerance 1e-3 of its size " +
                                   std::to_string(size) + ")";
    if (!options.repair) throw InputError(file, line, not_planar);
    // Ear clipping takes up to cubic time in the vertex count.
    if (kept > kMaxRepairedVertices)
        throw InputError(file, line,
                         not_planar + "; with more than " +
                             std::to_string(kMaxRepairedVertices) +
                             " vertices it is not cut into triangles");

    // Cut by ear clipping in the coordinate plane most nearly parallel to the
    // polygon's; each triangle is planar by construction.
    int drop = 0;
    unit.cwiseAbs().maxCoeff(&drop);
    const int axis_u = (drop + 1) % 3, axis_v = (drop + 2) % 3;
    triangles.clear();
    for (const auto& t : triangulate_polygon(verts, axis_u, axis_v)) {
        const Vec3 tri[3] = {verts[t[0]], verts[t[1]], verts[t[2]]};
        Aabb tbox;
        for (const Vec3& v : tri) tbox.extend(v);
        const double ts = static_cast<double>(tbox.extent().maxCoeff());
        if (newell_normal(tri).norm() > 1e-10 * ts * ts) triangles.push_back(t);
    }
    if (triangles.empty()) {
        ++repairs.degenerate_faces;
        return FaceOutcome::Dropped;
    }
    ++repairs.nonplanar_faces;
    return FaceOutcome::Triangles;
}

void clean_polygon(std::vector<Vec3>& verts, std::vector<Vec3>* normals,
                   const std::string& file, int line, const std::string& what) {
    LoadRepairs unused;
    std::vector<std::array<std::uint32_t, 3>> none;
    clean_polygon(verts, normals, file, line, what, LoadOptions{}, unused, none);
}

namespace {

std::string short_number(double v) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
}

// Bit pattern of a coordinate with -0 and +0 alike.
std::uint32_t float_key(float v) {
    return std::bit_cast<std::uint32_t>(v == 0.0f ? 0.0f : v);
}

}  // namespace

void check_coordinates(const Vec3& v, const std::string& file, int line,
                       const std::string& what) {
    for (int i = 0; i < 3; ++i)
        if (!(std::abs(v[i]) <= kMaxCoordinate))
            throw InputError(file, line,
                             what + " has a coordinate " + short_number(v[i]) +
                                 " beyond ±1e15 (areas and distances would "
                                 "overflow single precision)");
}

void check_emitted_power(const Scene& scene, const std::string& file) {
    double power = 0.0;
    const Geometry& g = scene.geometry;
    for (std::uint32_t p = 0; p < g.size(); ++p) {
        const double e = scene.material_of(p).emission.maxCoeff();
        if (!(e > 0.0)) continue;
        double area = 0.0;
        if (g.type(p) == PrimType::Triangle) {
            const Triangle& t = g.triangle(p);
            area = 0.5 * t.e1.cast<double>().cross(t.e2.cast<double>()).norm();
        } else if (g.type(p) == PrimType::Polygon || g.type(p) == PrimType::Patch) {
            area = 0.5 * newell_normal(g.polygon_vertices(p)).norm();
        }
        power += e * area;
        if (!(power <= kMaxPower))
            throw InputError(file, static_cast<int>(scene.prim_line[p]),
                             "emitted power (emission × area, summed up to this "
                             "face) reaches " +
                                 short_number(power) + ", beyond 1e30");
    }
}

std::int64_t CoincidentFaces::add(std::span<const Vec3> verts, std::int64_t id) {
    const std::size_t n = verts.size();
    if (n == 0) return -1;
    // Canonical start: the rotation that is lexicographically smallest.
    auto less = [](const Vec3& a, const Vec3& b) {
        for (int i = 0; i < 3; ++i) {
            const float x = a[i] == 0.0f ? 0.0f : a[i], y = b[i] == 0.0f ? 0.0f : b[i];
            if (x != y) return x < y;
        }
        return false;
    };
    std::size_t start = 0;
    for (std::size_t i = 1; i < n; ++i) {
        if (less(verts[i], verts[start])) {
            start = i;
        } else if (!less(verts[start], verts[i])) {
            // A tie (the same position twice): compare the whole rotations.
            for (std::size_t k = 1; k < n; ++k) {
                const Vec3& a = verts[(i + k) % n];
                const Vec3& b = verts[(start + k) % n];
                if (less(a, b)) {
                    start = i;
                    break;
                }
                if (less(b, a)) break;
            }
        }
    }
    std::uint64_t hash = 1469598103934665603ull ^ n;
    for (std::size_t k = 0; k < n; ++k)
        for (int i = 0; i < 3; ++i)
            hash = (hash ^ float_key(verts[(start + k) % n][i])) * 1099511628211ull;
    const auto [lo, hi] = m_entries.equal_range(hash);
    for (auto it = lo; it != hi; ++it) {
        const Entry& e = it->second;
        if (e.count != n) continue;
        bool same = true;
        for (std::size_t k = 0; k < n && same; ++k)
            same = m_pool[e.first + k] == verts[(start + k) % n];
        if (same) return e.id;
    }
    m_entries.emplace(hash, Entry{id, m_pool.size(), n});
    for (std::size_t k = 0; k < n; ++k) m_pool.push_back(verts[(start + k) % n]);
    return -1;
}

std::vector<std::string_view> split_words(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    auto space = [](char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
    };
    while (i < line.size()) {
        while (i < line.size() && space(line[i])) ++i;
        const std::size_t start = i;
        while (i < line.size() && !space(line[i])) ++i;
        if (i > start) words.push_back(line.substr(start, i - start));
    }
    return words;
}

std::string printable(std::string_view token) {
    std::string out(token.substr(0, 40));
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
            c = '?';
    if (token.size() > 40) out += "...";
    return out;
}

std::string to_lower(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return out;
}

}  // namespace lcts::detail
