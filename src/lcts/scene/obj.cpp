// Wavefront OBJ loader. Parsed here rather than by OpenMesh: OpenMesh's OBJ
// reader turns `usemtl` into a face colour (losing the material name, hence
// which face gets which Ke), reports no line numbers, and drops faces with
// repeated vertices with only a message on stderr.

#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "lcts/scene/load.h"
#include "lcts/scene/load_util.h"

namespace lcts {
namespace {

class ObjParser {
  public:
    ObjParser(const std::string& name, const MtlResolver& resolve,
              const LoadOptions& options)
        : m_name(name), m_resolve(resolve), m_options(options) {
        m_scene.source = name;
    }

    Scene parse(std::string_view text) {
        detail::for_each_line(text, [&](std::string_view line, int number) {
            m_line = number;
            parse_line(line);
        });
        return std::move(m_scene);
    }

  private:
    [[noreturn]] void fail(const std::string& message) const {
        throw InputError(m_name, m_line, message);
    }

    float number(std::string_view token, const char* what) const {
        float v = 0.0f;
        const detail::NumberStatus s = detail::parse_float(token, v);
        if (s == detail::NumberStatus::NotFinite)
            fail(std::string("non-finite ") + what + " '" + detail::printable(token) +
                 "'");
        if (s != detail::NumberStatus::Ok)
            fail(std::string("expected ") + what + ", got '" + detail::printable(token) +
                 "'");
        return v;
    }

    void parse_line(std::string_view line) {
        const auto hash = line.find('#');
        if (hash != std::string_view::npos) {
            parse_comment(line.substr(hash + 1));
            line = line.substr(0, hash);
        }
        const std::vector<std::string_view> w = detail::split_words(line);
        if (w.empty()) return;
        const std::string_view key = w[0];
        if (key == "v") {
            // x y z [w] or x y z r g b (vertex colours): only xyz is used.
            if (w.size() < 4 || w.size() > 8) fail("'v' needs 3 coordinates");
            Vec3 p;
            for (int i = 0; i < 3; ++i)
                p[i] = number(w[static_cast<std::size_t>(i) + 1], "vertex coordinate");
            for (std::size_t i = 4; i < w.size(); ++i) number(w[i], "vertex value");
            m_vertices.push_back(p);
        } else if (key == "vt" || key == "vn" || key == "vp") {
            if (w.size() < 2 || w.size() > 4)
                fail("'" + std::string(key) + "' needs 1 to 3 values");
            for (std::size_t i = 1; i < w.size(); ++i) number(w[i], "value");
            (key == "vt" ? m_texcoords : key == "vn" ? m_normals : m_params) += 1;
        } else if (key == "f") {
            parse_face(w);
        } else if (key == "mtllib") {
            if (w.size() < 2) fail("mtllib without a file name");
            // The whole rest of the line first: writers put names with blanks
            // there unquoted (`mtllib my room.mtl`).
            std::string whole;
            for (std::size_t i = 1; i < w.size(); ++i) {
                if (i > 1) whole += ' ';
                whole += w[i];
            }
            if (std::optional<MtlText> lib = m_resolve(whole)) {
                load_library(whole, *lib);
            } else {
                if (w.size() == 2)
                    fail("cannot open material library '" + detail::printable(whole) +
                         "'");
                for (std::size_t i = 1; i < w.size(); ++i) {
                    const std::string file(w[i]);
                    std::optional<MtlText> part = m_resolve(file);
                    if (!part)
                        fail("cannot open material library '" +
                             detail::printable(whole) + "' (nor '" +
                             detail::printable(file) + "')");
                    load_library(file, *part);
                }
            }
        } else if (key == "usemtl") {
            std::string mname;
            for (std::size_t i = 1; i < w.size(); ++i) {
                if (i > 1) mname += ' ';
                mname += w[i];
            }
            const auto it = m_material_of.find(mname);
            if (it == m_material_of.end())
                fail("unknown material '" + detail::printable(mname) + "'");
            m_current = static_cast<std::int64_t>(it->second);
        } else if (key == "o" || key == "g") {
            // `o name`, `g name...` (several group names are kept as one, joined
            // by blanks; a bare `g` is OBJ's "default" group).
            std::string gname;
            for (std::size_t i = 1; i < w.size(); ++i) {
                if (i > 1) gname += ' ';
                gname += w[i];
            }
            if (gname.empty()) gname = key == "g" ? "default" : "";
            if (key == "o")
                m_object =
                    gname.empty() ? kNoName : name_index(m_scene.object_names, gname);
            else
                m_group = name_index(m_scene.group_names, gname);
        } else if (key == "s" || key == "mg" || key == "l" || key == "p" ||
                   key == "usemap" || key == "maplib" || key == "lod" ||
                   key == "shadow_obj" || key == "trace_obj" || key == "bevel" ||
                   key == "c_interp" || key == "d_interp") {
            // Grouping, smoothing, lines, points and display attributes: ignored.
        } else if (key == "cstype" || key == "deg" || key == "bmat" || key == "step" ||
                   key == "curv" || key == "curv2" || key == "surf" || key == "parm" ||
                   key == "trim" || key == "hole" || key == "scrv" || key == "sp" ||
                   key == "end" || key == "con" || key == "ctech" || key == "stech") {
            fail("free-form geometry ('" + std::string(key) + "') is not supported");
        } else {
            fail("unknown OBJ statement '" + detail::printable(key) + "'");
        }
    }

    // `# camera from X Y Z at X Y Z up X Y Z angle DEG [hither H] [resolution N]`
    void parse_comment(std::string_view text) {
        const std::vector<std::string_view> w = detail::split_words(text);
        if (w.size() < 2 || w[0] != "camera" || w[1] != "from") return;
        Camera cam;
        std::size_t i = 2;
        auto vec3 = [&](const char* what) {
            if (i + 3 > w.size()) fail(std::string("camera comment: missing ") + what);
            Vec3 v;
            for (int k = 0; k < 3; ++k) v[k] = number(w[i++], what);
            return v;
        };
        auto keyword = [&](const char* kw) {
            if (i >= w.size() || w[i] != kw)
                fail(std::string("camera comment: expected '") + kw + "'");
            ++i;
        };
        cam.from = vec3("camera position");
        keyword("at");
        cam.at = vec3("camera target");
        keyword("up");
        cam.up = vec3("camera up vector");
        keyword("angle");
        if (i >= w.size()) fail("camera comment: missing angle");
        cam.angle = number(w[i++], "view angle");
        while (i < w.size()) {
            const std::string_view kw = w[i++];
            if (i >= w.size())
                fail("camera comment: missing value after '" + detail::printable(kw) +
                     "'");
            if (kw == "hither") {
                cam.hither = number(w[i++], "hither distance");
            } else if (kw == "resolution") {
                long long res = 0;
                if (detail::parse_int(w[i++], res) != detail::NumberStatus::Ok ||
                    res < 1 || res > 65536)
                    fail("camera comment: resolution must be an integer in [1, 65536]");
                cam.resolution = static_cast<int>(res);
            } else {
                fail("camera comment: unknown field '" + detail::printable(kw) + "'");
            }
        }
        const Vec3 dir = cam.at - cam.from;
        if (!(dir.squaredNorm() > 0.0f)) fail("camera 'from' and 'at' coincide");
        if (!(dir.normalized().cross(cam.up).squaredNorm() > 1e-12f))
            fail("camera up vector is zero or parallel to the view direction");
        if (!(cam.angle > 0.0f && cam.angle < 180.0f))
            fail("view angle must lie in (0, 180) degrees");
        if (cam.hither < 0.0f) fail("negative hither distance");
        m_scene.camera = cam;
    }

    // Resolves a 1-based (or negative, relative) OBJ index against `count`.
    std::size_t index(std::string_view token, std::size_t count, const char* what) const {
        long long i = 0;
        if (detail::parse_int(token, i) != detail::NumberStatus::Ok)
            fail(std::string("bad ") + what + " index '" + detail::printable(token) +
                 "'");
        const long long n = static_cast<long long>(count);
        if (i < 0) i += n + 1;
        if (i < 1 || i > n)
            fail(std::string(what) + " index '" + detail::printable(token) +
                 "' out of range (" + std::to_string(count) + " defined)");
        return static_cast<std::size_t>(i - 1);
    }

    void parse_face(const std::vector<std::string_view>& w) {
        if (w.size() < 4) fail("face needs at least 3 vertices");
        m_face.clear();
        for (std::size_t k = 1; k < w.size(); ++k) {
            // v, v/t, v//n or v/t/n
            const std::string_view ref = w[k];
            const std::size_t s1 = ref.find('/');
            const std::string_view v = ref.substr(0, s1);
            m_face.push_back(m_vertices[index(v, m_vertices.size(), "vertex")]);
            if (s1 == std::string_view::npos) continue;
            const std::string_view rest = ref.substr(s1 + 1);
            const std::size_t s2 = rest.find('/');
            const std::string_view t = rest.substr(0, s2);
            if (!t.empty()) index(t, m_texcoords, "texture coordinate");
            if (s2 != std::string_view::npos) {
                const std::string_view n = rest.substr(s2 + 1);
                if (n.find('/') != std::string_view::npos)
                    fail("bad face vertex '" + detail::printable(ref) + "'");
                if (!n.empty()) index(n, m_normals, "normal");
            }
        }
        const detail::FaceOutcome outcome =
            detail::clean_polygon(m_face, nullptr, m_name, m_line, "polygon", m_options,
                                  m_scene.repairs, m_triangles);
        if (outcome == detail::FaceOutcome::Dropped) return;
        if (outcome == detail::FaceOutcome::Whole) {
            add_polygon(m_face);
            return;
        }
        for (const auto& t : m_triangles) {
            const std::array<Vec3, 3> tri{m_face[t[0]], m_face[t[1]], m_face[t[2]]};
            add_polygon(tri);
        }
    }

    // Adds one checked polygon of the current face with its attributes.
    void add_polygon(std::span<const Vec3> verts) {
        if (const std::int64_t first = m_coincident.add(verts, m_line); first >= 0) {
            if (!m_options.repair)
                fail("face coincides with the face of line " + std::to_string(first) +
                     " (same vertices, same side)");
            ++m_scene.repairs.duplicate_faces;
            return;
        }
        if (verts.size() == 3)
            m_scene.geometry.add_triangle(verts[0], verts[1], verts[2]);
        else
            m_scene.geometry.add_polygon(verts);
        if (m_current < 0) {
            m_current = static_cast<std::int64_t>(m_scene.materials.size());
            m_scene.materials.push_back(detail::default_material());
        }
        m_scene.prim_material.push_back(static_cast<std::uint32_t>(m_current));
        m_scene.prim_line.push_back(static_cast<std::uint32_t>(m_line));
        m_scene.prim_object.push_back(m_object);
        m_scene.prim_group.push_back(m_group);
    }

    // The index of `name` in `names`, appended when new.
    std::uint32_t name_index(std::vector<std::string>& names, const std::string& name) {
        auto& index = &names == &m_scene.object_names ? m_object_of : m_group_of;
        const auto it = index.find(name);
        if (it != index.end()) return it->second;
        const auto k = static_cast<std::uint32_t>(names.size());
        names.push_back(name);
        index.emplace(name, k);
        return k;
    }

    void load_library(const std::string& file, const MtlText& lib) {
        if (!m_libraries.insert(file).second) return;
        std::istringstream in(lib.text);
        for (Material& m : load_mtl(in, lib.name)) {
            if (m_material_of.count(m.name))
                fail("material '" + detail::printable(m.name) +
                     "' defined in two libraries");
            m_material_of[m.name] = static_cast<std::uint32_t>(m_scene.materials.size());
            m_scene.materials.push_back(std::move(m));
        }
    }

    const std::string& m_name;
    const MtlResolver& m_resolve;
    const LoadOptions& m_options;
    std::vector<std::array<std::uint32_t, 3>> m_triangles;  // of a non-planar face
    Scene m_scene;
    int m_line = 0;
    std::vector<Vec3> m_vertices;
    std::size_t m_texcoords = 0, m_normals = 0, m_params = 0;
    std::map<std::string, std::uint32_t> m_material_of;
    std::set<std::string> m_libraries;
    std::int64_t m_current = -1;  // current material, -1: none yet
    std::uint32_t m_object = kNoName, m_group = kNoName;  // current `o` and `g`
    std::map<std::string, std::uint32_t> m_object_of, m_group_of;
    std::vector<Vec3> m_face;
    detail::CoincidentFaces m_coincident;
};

}  // namespace

MtlResolver mtl_files_in(const std::filesystem::path& dir) {
    return [dir](const std::string& file) -> std::optional<MtlText> {
        const std::filesystem::path path = dir / file;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) return std::nullopt;
        std::ifstream in(path, std::ios::binary);
        if (!in) return std::nullopt;
        return MtlText{detail::read_all(in, path.string()), path.string()};
    };
}

Scene load_obj(std::istream& in, const std::string& name, const MtlResolver& resolve,
               const LoadOptions& options) {
    const std::string text = detail::read_all(in, name);
    Scene scene = ObjParser(name, resolve, options).parse(text);
    detail::check_emitted_power(scene, name);
    return scene;
}

Scene load_obj(std::istream& in, const std::string& name,
               const std::filesystem::path& mtl_dir, const LoadOptions& options) {
    return load_obj(in, name, mtl_files_in(mtl_dir), options);
}

}  // namespace lcts
