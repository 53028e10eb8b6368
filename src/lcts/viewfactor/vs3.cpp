#include "lcts/viewfactor/vs3.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>

#include "lcts/geometry/polygon.h"

#include "lcts/scene/load_util.h"
#include "lcts/viewfactor/polygon_form_factor.h"

namespace lcts {
namespace {

// The View3D surface records: S radiates (a subsurface when it has a base),
// O only obstructs, M masks part of its base, N cuts a hole in its base.
enum class Kind { Surface, Obstruction, Mask, Null };

class Vs3Parser {
  public:
    explicit Vs3Parser(const std::string& name) : m_name(name) {
        m_file.scene.source = name;
        m_file.scene.materials.push_back(detail::default_material());
    }

    Vs3File parse(std::string_view text) {
        detail::for_each_line(text, [&](std::string_view line, int number) {
            if (m_done) return;
            m_line = number;
            parse_line(line);
        });
        m_line = 0;
        if (!m_format) fail("missing 'F 3' geometry line");
        if (m_surface_count == 0) fail("no surfaces");
        finish();
        return std::move(m_file);
    }

  private:
    struct Entry {
        Kind kind;
        std::vector<Vec3d> poly;  // counter-clockwise about `normal`
        Vec3d normal;             // unit
        int base;                 // index of the base entry, or -1
        int cmb;                  // surface number combined with, or 0
        double emit;
        std::string name;
        int line;

        bool radiating() const { return kind == Kind::Surface || kind == Kind::Mask; }
    };

    [[noreturn]] void fail(const std::string& message) const {
        throw InputError(m_name, m_line, message);
    }

    double number(std::string_view token, const char* what) const {
        // Validate as the other loaders do, then read in double precision.
        float check = 0.0f;
        const detail::NumberStatus s = detail::parse_float(token, check);
        if (s == detail::NumberStatus::NotFinite)
            fail(std::string("non-finite ") + what + " '" + detail::printable(token) +
                 "'");
        if (s != detail::NumberStatus::Ok)
            fail(std::string("expected ") + what + ", got '" + detail::printable(token) +
                 "'");
        if (!token.empty() && token.front() == '+') token.remove_prefix(1);
        double v = check;
        std::from_chars(token.data(), token.data() + token.size(), v);
        return v;
    }

    long long integer(std::string_view token, const char* what) const {
        long long v = 0;
        if (detail::parse_int(token, v) != detail::NumberStatus::Ok)
            fail(std::string("expected ") + what + ", got '" + detail::printable(token) +
                 "'");
        return v;
    }

    void parse_line(std::string_view line) {
        const auto bang = line.find('!');
        if (bang != std::string_view::npos) line = line.substr(0, bang);
        const std::vector<std::string_view> w = detail::split_words(line);
        if (w.empty()) return;
        const std::string key = detail::to_lower(w[0]);
        if (key == "t") {
            const auto at = line.find(w[0]) + w[0].size();
            std::string_view rest = line.substr(at);
            while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t'))
                rest.remove_prefix(1);
            m_file.title = std::string(rest);
        } else if (key == "c") {
            parse_control(w);
        } else if (key == "f") {
            if (w.size() != 2) fail("'F' needs the geometry format (3)");
            const long long f = integer(w[1], "geometry format");
            if (f == 2) fail("2-D geometry (F 2) is not supported");
            if (f != 3) fail("geometry format must be 3");
            m_format = true;
        } else if (key == "v") {
            if (!m_format) fail("'V' before 'F 3'");
            if (w.size() != 5) fail("'V' needs a number and 3 coordinates");
            const long long k = integer(w[1], "vertex number");
            if (k != static_cast<long long>(m_vertices.size()) + 1)
                fail("vertex number " + std::to_string(k) + " out of order (expected " +
                     std::to_string(m_vertices.size() + 1) + ")");
            m_vertices.emplace_back(static_cast<float>(number(w[2], "x")),
                                    static_cast<float>(number(w[3], "y")),
                                    static_cast<float>(number(w[4], "z")));
        } else if (key == "s" || key == "o" || key == "m" || key == "n") {
            if (!m_format) fail("surface before 'F 3'");
            parse_surface(w, key == "s"   ? Kind::Surface
                             : key == "o" ? Kind::Obstruction
                             : key == "m" ? Kind::Mask
                                          : Kind::Null);
        } else if (key == "end" || key == "e") {
            m_done = true;
        } else {
            fail("unknown View3D record '" + detail::printable(w[0]) + "'");
        }
    }

    void parse_control(const std::vector<std::string_view>& w) {
        Vs3Control& c = m_file.control;
        for (std::size_t i = 1; i < w.size(); ++i) {
            const std::string_view item = w[i];
            const auto eq = item.find('=');
            if (eq == std::string_view::npos)
                fail("control item '" + detail::printable(item) + "' is not key=value");
            const std::string key = detail::to_lower(item.substr(0, eq));
            const std::string_view value = item.substr(eq + 1);
            if (key == "eps") {
                c.eps = number(value, "eps");
                if (!(c.eps > 0.0 && c.eps < 1.0)) fail("eps must lie in (0, 1)");
                continue;
            }
            const long long v = integer(value, key.c_str());
            if (key == "encl") {
                if (v != 0 && v != 1) fail("encl must be 0 or 1");
                c.enclosure = v == 1;
            } else if (key == "emit") {
                if (v != 0 && v != 1) fail("emit must be 0 or 1");
                c.emit = v == 1;
            } else if (key == "list") {
                c.list = static_cast<int>(v);
            } else if (key == "maxu") {
                c.maxu = static_cast<int>(v);
            } else if (key == "maxo") {
                c.maxo = static_cast<int>(v);
            } else if (key == "mino") {
                c.mino = static_cast<int>(v);
            } else if (key == "row") {
                c.row = static_cast<int>(v);
            } else if (key == "col") {
                c.col = static_cast<int>(v);
            } else if (key == "prjd") {
            } else {
                fail("unknown control key '" + detail::printable(key) + "'");
            }
        }
    }

    void parse_surface(const std::vector<std::string_view>& w, Kind kind) {
        if (w.size() < 9 || w.size() > 10)
            fail("surface needs: n v1 v2 v3 v4 base cmb emit [name]");
        const long long k = integer(w[1], "surface number");
        if (k != m_surface_count + 1)
            fail("surface number " + std::to_string(k) + " out of order (expected " +
                 std::to_string(m_surface_count + 1) + ")");
        ++m_surface_count;
        std::vector<Vec3> poly;
        for (int i = 0; i < 4; ++i) {
            const long long v =
                integer(w[2 + static_cast<std::size_t>(i)], "vertex number");
            if (i == 3 && v == 0) break;
            if (v < 1 || v > static_cast<long long>(m_vertices.size()))
                fail("vertex " + std::to_string(v) + " is not defined");
            poly.push_back(m_vertices[static_cast<std::size_t>(v - 1)]);
        }
        const long long base = integer(w[6], "base surface");
        const long long cmb = integer(w[7], "combine surface");
        const double emit = number(w[8], "emittance");
        if (base < 0 || base >= k) fail("base must be 0 or a lower-numbered surface");
        if (cmb < 0 || cmb >= k) fail("cmb must be 0 or a lower-numbered surface");
        if (!(emit > 0.0 && emit <= 1.0)) fail("emittance must lie in (0, 1]");
        const std::string name =
            w.size() == 10 ? std::string(w[9]) : "S" + std::to_string(k);
        detail::clean_polygon(poly, nullptr, m_name, m_line,
                              "surface " + std::to_string(k));
        const Vec3d n = newell_normal(poly);
        if (poly.size() == 4) {
            for (std::size_t i = 0; i < 4; ++i) {
                const Vec3d a = poly[i].cast<double>(),
                            b = poly[(i + 1) % 4].cast<double>();
                const Vec3d c = poly[(i + 2) % 4].cast<double>();
                if ((b - a).cross(c - b).dot(n) < 0.0)
                    fail("surface " + std::to_string(k) + " is not convex");
            }
        }
        Entry e{kind, {}, n.normalized(), static_cast<int>(base) - 1,
                static_cast<int>(cmb), emit, name, m_line};
        for (const Vec3& v : poly) e.poly.push_back(v.cast<double>());
        const bool radiating = kind == Kind::Surface || kind == Kind::Mask;
        if (cmb > 0 && !radiating) fail("only S and M surfaces can combine");
        if (cmb > 0 && !m_entries[static_cast<std::size_t>(cmb - 1)].radiating())
            fail("cmb refers to a surface that does not radiate");
        if ((kind == Kind::Mask || kind == Kind::Null) && base == 0)
            fail("a mask or null surface needs a base surface");
        if (base > 0) check_embedded(e, m_entries[static_cast<std::size_t>(base - 1)]);
        m_entries.push_back(std::move(e));
    }

    // A subsurface, mask or null surface lies inside its base, in its plane,
    // facing the same way (S) or towards it (M, N).
    void check_embedded(const Entry& e, const Entry& base) const {
        if (base.kind == Kind::Mask || base.kind == Kind::Null)
            fail("the base of a surface cannot be a mask or null surface");
        if (e.kind != Kind::Surface && base.kind != Kind::Surface)
            fail("a mask or null surface needs an S surface as its base");
        const double tol = kEmbedTolerance * extent(base.poly);
        for (const Vec3d& v : e.poly)
            if (std::abs(base.normal.dot(v - base.poly[0])) > tol)
                fail("a subsurface must lie in the plane of its base");
        const double facing = e.normal.dot(base.normal);
        if (e.kind == Kind::Surface && facing < 0.9999)
            fail("a subsurface must face the same way as its base");
        if (e.kind != Kind::Surface && facing > -0.9999)
            fail("a mask or null surface must face its base (opposite normals)");
        const std::size_t m = base.poly.size();
        for (const Vec3d& v : e.poly) {
            for (std::size_t i = 0; i < m; ++i) {
                const Vec3d edge = base.poly[(i + 1) % m] - base.poly[i];
                const Vec3d inward = base.normal.cross(edge).normalized();
                if (inward.dot(v - base.poly[i]) < -tol)
                    fail("a subsurface must lie inside its base");
            }
        }
    }

    // Adds the surfaces to the scene and the surface set: each S and O
    // surface's geometry is its polygon less the polygons embedded in it; an M
    // surface is its own polygon, whose area the base keeps as a contact (F
    // from the mask to its base is 1); an N surface removes its area from the
    // base and is no surface itself.
    void finish() {
        const std::size_t count = m_entries.size();
        std::vector<std::vector<std::size_t>> embedded(count);
        for (std::size_t k = 0; k < count; ++k)
            if (m_entries[k].base >= 0)
                embedded[static_cast<std::size_t>(m_entries[k].base)].push_back(k);

        SurfaceSet& set = m_file.surfaces;
        std::vector<std::int64_t> surface_of(count, -1);
        for (std::size_t k = 0; k < count; ++k) {
            const Entry& e = m_entries[k];
            if (e.kind == Kind::Null) continue;
            m_line = e.line;
            std::vector<std::vector<Vec3d>> cuts;
            double embedded_area = 0.0;
            for (const std::size_t c : embedded[k]) {
                // Counter-clockwise about the base's normal, as the base.
                cuts.push_back(m_entries[c].poly);
                if (m_entries[c].kind != Kind::Surface)
                    std::reverse(cuts.back().begin(), cuts.back().end());
                embedded_area += polygon_area(m_entries[c].poly);
            }
            const std::vector<std::vector<Vec3d>> pieces = subtract_convex_polygons(
                {e.poly}, cuts, e.normal, kEmbedTolerance * extent(e.poly));
            double left = 0.0;
            for (const std::vector<Vec3d>& p : pieces) left += polygon_area(p);
            const double whole = polygon_area(e.poly);
            if (std::abs(whole - embedded_area - left) > 1e-6 * whole)
                fail("the surfaces embedded in surface " + std::to_string(k + 1) +
                     " overlap");

            std::int64_t s = -1;
            if (e.radiating()) {
                std::size_t target = k;
                while (m_entries[target].cmb > 0)
                    target = static_cast<std::size_t>(m_entries[target].cmb - 1);
                if (surface_of[target] < 0) {
                    surface_of[target] = static_cast<std::int64_t>(set.surfaces.size());
                    set.surfaces.push_back(
                        {m_entries[target].name, 0.0, m_entries[target].emit, {}});
                }
                s = surface_of[target];
                surface_of[k] = s;
            }
            for (const std::vector<Vec3d>& p : pieces) add_piece(p, e, s);
            if (e.kind == Kind::Mask) {
                // The base keeps the masked area, which sees only the mask.
                const auto base = static_cast<std::size_t>(surface_of[
                    static_cast<std::size_t>(e.base)]);
                const double a = polygon_area(e.poly);
                set.surfaces[base].area += a;
                set.contacts.push_back({base, static_cast<std::size_t>(s), a});
            }
        }
    }

    // One convex piece of entry `e` as a scene primitive and, for a radiating
    // surface `s` (>= 0), a piece of that surface.
    void add_piece(const std::vector<Vec3d>& polygon, const Entry& e, std::int64_t s) {
        std::vector<Vec3> verts;
        for (const Vec3d& v : polygon) verts.push_back(v.cast<float>());
        Scene& scene = m_file.scene;
        const std::uint32_t prim =
            verts.size() == 3 ? scene.geometry.add_triangle(verts[0], verts[1], verts[2])
                              : scene.geometry.add_polygon(verts);
        scene.prim_material.push_back(0);
        scene.prim_line.push_back(static_cast<std::uint32_t>(e.line));
        scene.prim_object.push_back(static_cast<std::uint32_t>(scene.object_names.size()));
        scene.object_names.push_back(e.name);
        if (s < 0) return;
        SurfaceSet& set = m_file.surfaces;
        SurfacePiece piece;
        const Vec3d n = newell_normal(verts);
        piece.normal = n.normalized();
        piece.area = 0.5 * n.norm();
        piece.vertices = std::move(verts);
        piece.prim = prim;
        piece.surface = static_cast<std::uint32_t>(s);
        set.surfaces[static_cast<std::size_t>(s)].area += piece.area;
        set.surfaces[static_cast<std::size_t>(s)].pieces.push_back(
            static_cast<std::uint32_t>(set.pieces.size()));
        set.pieces.push_back(std::move(piece));
    }

    // The largest distance of a vertex of `poly` from its first vertex.
    static double extent(const std::vector<Vec3d>& poly) {
        double d = 0.0;
        for (const Vec3d& v : poly) d = std::max(d, (v - poly[0]).norm());
        return d;
    }

    // Embedded surfaces within this share of their base's size of its plane
    // and edges count as on them.
    static constexpr double kEmbedTolerance = 1e-5;

    const std::string& m_name;
    Vs3File m_file;
    int m_line = 0;
    bool m_format = false, m_done = false;
    long long m_surface_count = 0;
    std::vector<Vec3> m_vertices;
    std::vector<Entry> m_entries;
};

}  // namespace

Vs3File load_vs3(std::istream& in, const std::string& name) {
    const std::string text = detail::read_all(in, name);
    return Vs3Parser(name).parse(text);
}

Vs3File load_vs3_file(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
        throw InputError(path, 0, "no such file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open file");
    return load_vs3(in, path);
}

}  // namespace lcts
