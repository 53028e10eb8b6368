#include "lcts/viewfactor/vs3.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>

#include "lcts/scene/load_util.h"

namespace lcts {
namespace {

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
        } else if (key == "s" || key == "o") {
            if (!m_format) fail("surface before 'F 3'");
            parse_surface(w, key == "s");
        } else if (key == "m" || key == "n") {
            fail("subsurfaces ('" + std::string(w[0]) + "') are not supported");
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

    void parse_surface(const std::vector<std::string_view>& w, bool radiating) {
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
        if (base != 0) fail("subsurfaces (base != 0) are not supported");
        if (cmb < 0 || cmb >= k) fail("cmb must be 0 or a lower-numbered surface");
        if (!(emit > 0.0 && emit <= 1.0)) fail("emittance must lie in (0, 1]");
        const std::string name =
            w.size() == 10 ? std::string(w[9]) : "S" + std::to_string(k);
        detail::clean_polygon(poly, nullptr, m_name, m_line,
                              "surface " + std::to_string(k));
        if (poly.size() == 4) {
            const Vec3d n = newell_normal(poly);
            for (std::size_t i = 0; i < 4; ++i) {
                const Vec3d a = poly[i].cast<double>(),
                            b = poly[(i + 1) % 4].cast<double>();
                const Vec3d c = poly[(i + 2) % 4].cast<double>();
                if ((b - a).cross(c - b).dot(n) < 0.0)
                    fail("surface " + std::to_string(k) + " is not convex");
            }
        }
        Scene& s = m_file.scene;
        const std::uint32_t prim =
            poly.size() == 3 ? s.geometry.add_triangle(poly[0], poly[1], poly[2])
                             : s.geometry.add_polygon(poly);
        s.prim_material.push_back(0);
        s.prim_line.push_back(static_cast<std::uint32_t>(m_line));
        s.prim_object.push_back(static_cast<std::uint32_t>(s.object_names.size()));
        s.object_names.push_back(name);
        Entry e{prim, radiating, static_cast<int>(cmb), emit, name, m_line};
        if (cmb > 0 && !m_entries[static_cast<std::size_t>(cmb - 1)].radiating)
            fail("cmb refers to an obstruction-only surface");
        if (cmb > 0 && !radiating) fail("an obstruction-only surface cannot combine");
        m_entries.push_back(e);
    }

    void finish() {
        SurfaceSet& set = m_file.surfaces;
        std::vector<std::int64_t> surface_of(m_entries.size(), -1);
        for (std::size_t k = 0; k < m_entries.size(); ++k) {
            const Entry& e = m_entries[k];
            if (!e.radiating) continue;
            std::size_t target = k;
            while (m_entries[target].cmb > 0)
                target = static_cast<std::size_t>(m_entries[target].cmb - 1);
            if (surface_of[target] < 0) {
                surface_of[target] = static_cast<std::int64_t>(set.surfaces.size());
                set.surfaces.push_back(
                    {m_entries[target].name, 0.0, m_entries[target].emit, {}});
            }
            const auto s = static_cast<std::uint32_t>(surface_of[target]);
            const std::span<const Vec3> v =
                m_file.scene.geometry.type(e.prim) == PrimType::Triangle
                    ? std::span<const Vec3>()
                    : m_file.scene.geometry.polygon_vertices(e.prim);
            std::vector<Vec3> verts;
            if (v.empty()) {
                const Triangle& t = m_file.scene.geometry.triangle(e.prim);
                verts = {t.v0, t.v0 + t.e1, t.v0 + t.e2};
            } else {
                verts.assign(v.begin(), v.end());
            }
            SurfacePiece piece;
            const Vec3d n = newell_normal(verts);
            piece.normal = n.normalized();
            piece.area = 0.5 * n.norm();
            piece.vertices = std::move(verts);
            piece.prim = e.prim;
            piece.surface = s;
            set.surfaces[s].area += piece.area;
            set.surfaces[s].pieces.push_back(
                static_cast<std::uint32_t>(set.pieces.size()));
            set.pieces.push_back(std::move(piece));
        }
    }

    struct Entry {
        std::uint32_t prim;
        bool radiating;
        int cmb;
        double emit;
        std::string name;
        int line;
    };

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
