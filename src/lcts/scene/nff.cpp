// NFF loader (REFERENCES §7): a hand tokenizer over the whole file, because
// records may span lines (`c` on one line or three) and the SPD files are large.

#include <array>
#include <cmath>
#include <map>
#include <string_view>

#include "lcts/scene/load.h"
#include "lcts/scene/load_util.h"

namespace lcts {
namespace {

bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

/// Whitespace-separated tokens with their 1-based line; `#` starts a comment
/// that runs to the end of the line.
class Tokenizer {
  public:
    explicit Tokenizer(std::string_view text) : m_text(text) {}

    /// The next token, or false at the end of the text.
    bool next(std::string_view& token, int& line) {
        skip();
        if (m_pos >= m_text.size()) return false;
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && !is_space(m_text[m_pos])) ++m_pos;
        token = m_text.substr(start, m_pos - start);
        line = m_line;
        return true;
    }
    /// The next token without consuming it.
    bool peek(std::string_view& token) {
        const std::size_t pos = m_pos;
        const int line = m_line;
        int ignored = 0;
        const bool ok = next(token, ignored);
        m_pos = pos;
        m_line = line;
        return ok;
    }
    int line() const { return m_line; }

  private:
    void skip() {
        while (m_pos < m_text.size()) {
            const char c = m_text[m_pos];
            if (c == '\n') {
                ++m_line;
                ++m_pos;
            } else if (is_space(c)) {
                ++m_pos;
            } else if (c == '#') {
                while (m_pos < m_text.size() && m_text[m_pos] != '\n') ++m_pos;
            } else {
                return;
            }
        }
    }

    std::string_view m_text;
    std::size_t m_pos = 0;
    int m_line = 1;
};

class NffParser {
  public:
    NffParser(std::string_view text, const std::string& name, const LoadOptions& options)
        : m_tokens(text), m_name(name), m_options(options) {
        m_scene.source = name;
    }

    Scene parse() {
        std::string_view token;
        int line = 0;
        while (m_tokens.next(token, line)) {
            m_record = token;
            m_record_line = line;
            if (token == "v") {
                parse_view();
            } else if (token == "b") {
                m_scene.background = color("background colour");
            } else if (token == "l") {
                parse_light();
            } else if (token == "f") {
                parse_material();
            } else if (token == "s") {
                parse_sphere();
            } else if (token == "p") {
                parse_polygon(false);
            } else if (token == "pp") {
                parse_polygon(true);
            } else if (token == "c") {
                parse_cone();
            } else {
                fail(line, "unknown NFF keyword '" + printable(token) + "'");
            }
        }
        return std::move(m_scene);
    }

  private:
    [[noreturn]] void fail(int line, const std::string& message) const {
        throw InputError(m_name, line, message);
    }

    static std::string printable(std::string_view token) {
        return detail::printable(token);
    }

    std::string_view next_token(const char* what) {
        std::string_view token;
        // At the end of the file m_line still holds the last token's line.
        if (!m_tokens.next(token, m_line))
            fail(m_line, "unexpected end of file in '" + std::string(m_record) +
                             "' record of line " + std::to_string(m_record_line) +
                             " (expected " + what + ")");
        return token;
    }

    float number(const char* what) {
        const std::string_view token = next_token(what);
        float value = 0.0f;
        switch (detail::parse_float(token, value)) {
            case detail::NumberStatus::Ok:
                return value;
            case detail::NumberStatus::NotFinite:
                fail(m_line,
                     std::string("non-finite ") + what + " '" + printable(token) + "'");
            case detail::NumberStatus::NotNumber:
                break;
        }
        fail(m_line,
             std::string("expected ") + what + ", got '" + printable(token) + "'");
    }

    long long integer(const char* what) {
        const std::string_view token = next_token(what);
        long long value = 0;
        if (detail::parse_int(token, value) != detail::NumberStatus::Ok)
            fail(m_line,
                 std::string("expected ") + what + ", got '" + printable(token) + "'");
        return value;
    }

    Vec3 vec3(const char* what) {
        const float x = number(what);
        const float y = number(what);
        const float z = number(what);
        return {x, y, z};
    }

    Vec3 color(const char* what) {
        const Vec3 c = vec3(what);
        if ((c.array() < 0.0f).any()) fail(m_line, std::string("negative ") + what);
        return c;
    }

    void keyword(std::string_view expected) {
        const std::string_view token = next_token(std::string(expected).c_str());
        if (token != expected)
            fail(m_line, "expected '" + std::string(expected) + "' in view block, got '" +
                             printable(token) + "'");
    }

    void parse_view() {
        Camera cam;
        keyword("from");
        cam.from = vec3("camera position");
        keyword("at");
        cam.at = vec3("camera target");
        keyword("up");
        cam.up = vec3("camera up vector");
        keyword("angle");
        cam.angle = number("view angle");
        keyword("hither");
        cam.hither = number("hither distance");
        keyword("resolution");
        const long long rx = integer("x resolution");
        const long long ry = integer("y resolution");
        const Vec3 dir = cam.at - cam.from;
        if (!(dir.squaredNorm() > 0.0f))
            fail(m_record_line, "camera 'from' and 'at' coincide");
        if (!(dir.normalized().cross(cam.up).squaredNorm() > 1e-12f))
            fail(m_record_line,
                 "camera up vector is zero or parallel to the view direction");
        if (!(cam.angle > 0.0f && cam.angle < 180.0f))
            fail(m_record_line, "view angle must lie in (0, 180) degrees");
        if (cam.hither < 0.0f) fail(m_record_line, "negative hither distance");
        if (rx < 1 || ry < 1 || rx > 65536 || ry > 65536)
            fail(m_line, "resolution must lie in [1, 65536]");
        cam.resolution = static_cast<int>(rx);
        m_scene.camera = cam;
    }

    void parse_light() {
        PointLight light;
        light.position = vec3("light position");
        std::string_view token;
        float ignored = 0.0f;
        // The colour is optional: present when the next token is a number.
        if (m_tokens.peek(token) &&
            detail::parse_float(token, ignored) != detail::NumberStatus::NotNumber)
            light.color = color("light colour");
        m_scene.lights.push_back(light);
    }

    void parse_material() {
        std::array<float, 8> key{};
        const Vec3 rgb = color("material colour");
        key[0] = rgb.x();
        key[1] = rgb.y();
        key[2] = rgb.z();
        key[3] = number("Kd");
        key[4] = number("Ks");
        key[5] = number("shine");
        key[6] = number("transmittance");
        key[7] = number("index of refraction");
        if ((rgb.array() > 1.0f).any())
            fail(m_record_line, "material colour outside [0, 1]");
        if (!(key[3] >= 0.0f && key[3] <= 1.0f)) fail(m_record_line, "Kd outside [0, 1]");
        const auto [it, inserted] = m_material_of.try_emplace(
            key, static_cast<std::uint32_t>(m_scene.materials.size()));
        if (inserted) {
            Material m;
            m.name = "nff-" + std::to_string(m_scene.materials.size()) + "-line-" +
                     std::to_string(m_record_line);
            m.color = rgb;
            m.reflectance = key[3] * rgb;
            m.emission = Vec3::Zero();
            m_scene.materials.push_back(m);
        }
        m_current = static_cast<std::int64_t>(it->second);
    }

    void add_primitive(std::uint32_t prim) {
        if (m_current < 0) {
            m_current = static_cast<std::int64_t>(m_scene.materials.size());
            m_scene.materials.push_back(detail::default_material());
        }
        (void)prim;
        m_scene.prim_material.push_back(static_cast<std::uint32_t>(m_current));
        m_scene.prim_line.push_back(static_cast<std::uint32_t>(m_record_line));
    }

    void parse_sphere() {
        const Vec3 c = vec3("sphere centre");
        const float r = number("sphere radius");
        if (!(r > 0.0f)) fail(m_line, "sphere radius must be positive");
        detail::check_coordinates(c + Vec3::Constant(r), m_name, m_record_line, "sphere");
        detail::check_coordinates(c - Vec3::Constant(r), m_name, m_record_line, "sphere");
        add_primitive(m_scene.geometry.add_sphere(c, r));
    }

    void parse_cone() {
        const Vec3 base = vec3("cone base");
        const float rb = number("cone base radius");
        const Vec3 apex = vec3("cone apex");
        const float ra = number("cone apex radius");
        if (rb < 0.0f || ra < 0.0f) fail(m_record_line, "negative cone radius");
        if (rb == 0.0f && ra == 0.0f) fail(m_record_line, "cone with both radii zero");
        if (base == apex) fail(m_record_line, "cone base and apex coincide");
        for (const float s : {-1.0f, 1.0f}) {
            detail::check_coordinates(base + s * Vec3::Constant(rb), m_name,
                                      m_record_line, "cone");
            detail::check_coordinates(apex + s * Vec3::Constant(ra), m_name,
                                      m_record_line, "cone");
        }
        add_primitive(m_scene.geometry.add_cone(base, rb, apex, ra));
    }

    void parse_polygon(bool patch) {
        const long long n = integer("vertex count");
        if (n < 3)
            fail(m_line, "polygon needs at least 3 vertices, got " + std::to_string(n));
        m_verts.clear();
        m_normals.clear();
        for (long long i = 0; i < n; ++i) {
            m_verts.push_back(vec3("polygon vertex"));
            if (patch) m_normals.push_back(vec3("patch normal"));
        }
        const detail::FaceOutcome outcome = detail::clean_polygon(
            m_verts, patch ? &m_normals : nullptr, m_name, m_record_line,
            patch ? "patch" : "polygon", m_options, m_scene.repairs, m_triangles);
        if (outcome == detail::FaceOutcome::Dropped) return;
        if (outcome == detail::FaceOutcome::Whole) {
            add_polygon(m_verts, patch ? m_normals : std::vector<Vec3>{});
            return;
        }
        for (const auto& t : m_triangles) {
            std::vector<Vec3> tri{m_verts[t[0]], m_verts[t[1]], m_verts[t[2]]}, tn;
            if (patch) tn = {m_normals[t[0]], m_normals[t[1]], m_normals[t[2]]};
            add_polygon(tri, tn);
        }
    }

    // Adds one checked polygon (a patch when `normals` is not empty), or drops
    // it when it coincides with an earlier one and repairs are on.
    void add_polygon(std::span<const Vec3> verts, std::span<const Vec3> normals) {
        if (const std::int64_t first = m_coincident.add(verts, m_record_line);
            first >= 0) {
            if (!m_options.repair)
                fail(m_record_line, "polygon coincides with the polygon of line " +
                                        std::to_string(first) +
                                        " (same vertices, same side)");
            ++m_scene.repairs.duplicate_faces;
            return;
        }
        add_primitive(m_scene.geometry.add_polygon(verts, normals));
    }

    Tokenizer m_tokens;
    const std::string& m_name;
    const LoadOptions& m_options;
    std::vector<std::array<std::uint32_t, 3>> m_triangles;  // of a non-planar polygon
    Scene m_scene;
    std::map<std::array<float, 8>, std::uint32_t> m_material_of;
    std::int64_t m_current = -1;  // current material, -1: none yet
    std::string_view m_record;    // keyword of the record being parsed
    int m_record_line = 0;
    int m_line = 0;  // line of the last token read
    std::vector<Vec3> m_verts, m_normals;
    detail::CoincidentFaces m_coincident;
};

}  // namespace

Scene load_nff(std::istream& in, const std::string& name, const LoadOptions& options) {
    const std::string text = detail::read_all(in, name);
    return NffParser(text, name, options).parse();
}

}  // namespace lcts
