// PLY loader: one pass over the header and the body, ASCII or binary of either
// byte order. Elements may come in any order and carry any properties; the
// reader takes x, y, z and an optional colour from `vertex`, the vertex index
// list and an optional colour from `face`, and steps over every other
// property and element. Faces are resolved against the vertices once the
// whole body is read, and each becomes one primitive (triangle or polygon),
// or several triangles when a tolerant load cuts a non-planar face.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>

#include "lcts/scene/load.h"
#include "lcts/scene/load_util.h"

namespace lcts {
namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(std::string_view s, PlyType& t) {
    if (s == "char" || s == "int8")
        t = PlyType::Int8;
    else if (s == "uchar" || s == "uint8")
        t = PlyType::UInt8;
    else if (s == "short" || s == "int16")
        t = PlyType::Int16;
    else if (s == "ushort" || s == "uint16")
        t = PlyType::UInt16;
    else if (s == "int" || s == "int32")
        t = PlyType::Int32;
    else if (s == "uint" || s == "uint32")
        t = PlyType::UInt32;
    else if (s == "float" || s == "float32")
        t = PlyType::Float32;
    else if (s == "double" || s == "float64")
        t = PlyType::Float64;
    else
        return false;
    return true;
}

std::size_t type_size(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8:
            return 1;
        case PlyType::Int16:
        case PlyType::UInt16:
            return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32:
            return 4;
        case PlyType::Float64:
            return 8;
    }
    return 0;
}

bool is_integer(PlyType t) {
    return t != PlyType::Float32 && t != PlyType::Float64;
}

// Range of an integer type.
std::pair<long long, long long> integer_range(PlyType t) {
    switch (t) {
        case PlyType::Int8:
            return {-128, 127};
        case PlyType::UInt8:
            return {0, 255};
        case PlyType::Int16:
            return {-32768, 32767};
        case PlyType::UInt16:
            return {0, 65535};
        case PlyType::Int32:
            return {-2147483648LL, 2147483647LL};
        default:
            return {0, 4294967295LL};
    }
}

// What the reader does with a property's values.
enum class Role { Skip, X, Y, Z, Indices, Red, Green, Blue };

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;
    bool list = false;
    PlyType count_type = PlyType::UInt8;
    Role role = Role::Skip;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

// Longest face accepted, and the largest element count.
constexpr std::uint64_t kMaxListLength = 1u << 16;
constexpr std::uint64_t kMaxCount = 1u << 28;

// A face as read: its slice of the index array, where it came from, its colour.
struct FaceRow {
    std::size_t first = 0;
    std::uint32_t size = 0;
    int line = 0;              // ASCII: line of the row
    std::size_t offset = 0;    // binary: byte offset of the row
    std::int32_t colour = -1;  // index into the colours, -1: none
};

class PlyReader {
  public:
    PlyReader(std::string_view text, const std::string& name, const LoadOptions& options)
        : m_text(text), m_name(name), m_options(options) {}

    Scene read() {
        parse_header();
        assign_roles();
        read_body();
        return build();
    }

  private:
    [[noreturn]] void fail(int line, const std::string& message) const {
        throw InputError(m_name, line, message);
    }

    bool binary() const { return m_format != PlyFormat::Ascii; }

    // The row being read, for messages: "face 3" or, in binary files,
    // "face 3 (byte offset 1234)".
    std::string row_label() const {
        std::string label =
            detail::printable(m_element->name) + " " + std::to_string(m_row);
        if (binary()) label += " (byte offset " + std::to_string(m_row_offset) + ")";
        return label;
    }

    // Fails at the current row: the line of the last token (ASCII) or line 0.
    [[noreturn]] void fail_row(const std::string& message) const {
        throw InputError(m_name, binary() ? 0 : m_token_line,
                         row_label() + ": " + message);
    }

    // ------------------------------------------------------------- header

    void parse_header() {
        int line = 0;
        std::size_t pos = 0;
        bool ended = false, have_format = false;
        while (pos < m_text.size()) {
            std::size_t end = m_text.find('\n', pos);
            if (end == std::string_view::npos) end = m_text.size();
            std::string_view text = m_text.substr(pos, end - pos);
            if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
            pos = std::min(end + 1, m_text.size());
            ++line;
            const std::vector<std::string_view> w = detail::split_words(text);
            if (line == 1) {
                if (w.size() != 1 || w[0] != "ply")
                    fail(1, "not a PLY file (no 'ply' magic)");
                continue;
            }
            if (w.empty()) continue;
            if (w[0] == "comment" || w[0] == "obj_info") continue;
            if (w[0] == "format") {
                if (have_format) fail(line, "two format lines");
                if (w.size() != 3 || w[2] != "1.0") fail(line, "bad PLY format line");
                if (w[1] == "ascii")
                    m_format = PlyFormat::Ascii;
                else if (w[1] == "binary_little_endian")
                    m_format = PlyFormat::BinaryLittle;
                else if (w[1] == "binary_big_endian")
                    m_format = PlyFormat::BinaryBig;
                else
                    fail(line, "unknown PLY format '" + detail::printable(w[1]) + "'");
                have_format = true;
            } else if (w[0] == "element") {
                long long count = 0;
                if (w.size() != 3 ||
                    detail::parse_int(w[2], count) != detail::NumberStatus::Ok ||
                    count < 0 || static_cast<std::uint64_t>(count) > kMaxCount)
                    fail(line, "bad element line");
                m_elements.push_back(
                    {std::string(w[1]), static_cast<std::uint64_t>(count), {}});
            } else if (w[0] == "property") {
                if (m_elements.empty()) fail(line, "property before any element");
                PlyProperty p;
                if (w.size() == 5 && w[1] == "list") {
                    p.list = true;
                    if (!parse_type(w[2], p.count_type) || !is_integer(p.count_type) ||
                        !parse_type(w[3], p.type))
                        fail(line, "bad list property types");
                    p.name = std::string(w[4]);
                } else if (w.size() == 3) {
                    if (!parse_type(w[1], p.type))
                        fail(line,
                             "unknown property type '" + detail::printable(w[1]) + "'");
                    p.name = std::string(w[2]);
                } else {
                    fail(line, "bad property line");
                }
                for (const PlyProperty& q : m_elements.back().properties)
                    if (q.name == p.name)
                        fail(line, "property '" + detail::printable(p.name) +
                                       "' defined twice in one element");
                m_elements.back().properties.push_back(p);
            } else if (w[0] == "end_header") {
                if (w.size() != 1) fail(line, "bad end_header line");
                ended = true;
                break;
            } else {
                fail(line, "unknown PLY header line '" + detail::printable(w[0]) + "'");
            }
        }
        if (!ended) fail(line, "PLY header without end_header");
        if (!have_format) fail(line, "PLY header without format line");
        m_pos = pos;
        m_line = line + 1;
        m_token_line = line;
        m_header_end = line;
    }

    // Which properties feed the scene; everything else is stepped over.
    void assign_roles() {
        const int line = m_header_end;
        for (std::size_t e = 0; e < m_elements.size(); ++e) {
            PlyElement& el = m_elements[e];
            if (el.properties.empty() && el.count > 0)
                fail(line,
                     "element '" + detail::printable(el.name) + "' has no properties");
            if (el.name == "vertex") {
                if (m_vertex_element) fail(line, "two vertex elements");
                m_vertex_element = e;
                int xyz = 0;
                for (PlyProperty& p : el.properties) {
                    if (p.name != "x" && p.name != "y" && p.name != "z") continue;
                    if (p.list) fail(line, "vertex property " + p.name + " is a list");
                    p.role = p.name == "x" ? Role::X : p.name == "y" ? Role::Y : Role::Z;
                    ++xyz;
                }
                if (xyz != 3) fail(line, "vertex element needs properties x, y and z");
                m_vertex_colours = assign_colour_roles(el);
            } else if (el.name == "face") {
                if (m_face_element) fail(line, "two face elements");
                m_face_element = e;
                int lists = 0;
                for (PlyProperty& p : el.properties) {
                    if (p.list &&
                        (p.name == "vertex_indices" || p.name == "vertex_index")) {
                        if (!is_integer(p.type))
                            fail(line, "vertex indices must be integers");
                        p.role = Role::Indices;
                        ++lists;
                    }
                }
                if (lists != 1) fail(line, "face element needs one vertex_indices list");
                m_face_colours = assign_colour_roles(el);
            }
        }
        if (!m_vertex_element || m_elements[*m_vertex_element].count == 0)
            fail(line, "PLY file has no vertices");
        if (!m_face_element || m_elements[*m_face_element].count == 0)
            fail(line, "PLY file has no faces");
    }

    // Scalar `red`, `green` and `blue` in uchar (0-255) or float (0-1) become
    // colour roles when all three are there; other types are stepped over.
    static bool assign_colour_roles(PlyElement& el) {
        int colours = 0;
        for (PlyProperty& p : el.properties) {
            if (p.list || (p.name != "red" && p.name != "green" && p.name != "blue"))
                continue;
            if (p.type != PlyType::UInt8 && is_integer(p.type)) continue;
            p.role = p.name == "red"     ? Role::Red
                     : p.name == "green" ? Role::Green
                                         : Role::Blue;
            ++colours;
        }
        if (colours == 3) return true;
        for (PlyProperty& p : el.properties)
            if (p.role == Role::Red || p.role == Role::Green || p.role == Role::Blue)
                p.role = Role::Skip;
        return false;
    }

    // The index of `rgb` among the distinct colours, appended when new.
    std::int32_t colour_index(const Vec3& rgb) {
        const auto [it, inserted] =
            m_colour_of.try_emplace(std::array{rgb.x(), rgb.y(), rgb.z()},
                                    static_cast<std::int32_t>(m_colours.size()));
        if (inserted) m_colours.push_back(rgb);
        return it->second;
    }

    // --------------------------------------------------------------- body

    static bool is_space(char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
    }

    // The next ASCII token; m_token_line is its line.
    std::string_view token() {
        while (m_pos < m_text.size() && is_space(m_text[m_pos])) {
            if (m_text[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
        if (m_pos >= m_text.size()) fail_row("unexpected end of PLY data");
        m_token_line = m_line;
        if (m_row_line == 0) m_row_line = m_line;
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && !is_space(m_text[m_pos])) ++m_pos;
        return m_text.substr(start, m_pos - start);
    }

    // One value of type `t`. A NaN or infinity in a value the scene uses
    // (`used`) throws; elsewhere it is stepped over (returned as 0).
    double value(PlyType t, bool used) {
        if (!binary()) return ascii_value(t, used);
        const std::size_t size = type_size(t);
        if (m_text.size() - m_pos < size) truncated();
        const char* at = m_text.data() + m_pos;
        m_pos += size;
        switch (t) {
            case PlyType::Int8:
                return load<std::int8_t>(at);
            case PlyType::UInt8:
                return load<std::uint8_t>(at);
            case PlyType::Int16:
                return load<std::int16_t>(at);
            case PlyType::UInt16:
                return load<std::uint16_t>(at);
            case PlyType::Int32:
                return load<std::int32_t>(at);
            case PlyType::UInt32:
                return load<std::uint32_t>(at);
            case PlyType::Float32:
                return checked(load<float>(at), used);
            case PlyType::Float64:
                return checked(load<double>(at), used);
        }
        return 0.0;
    }

    // A binary value in the file's byte order.
    template <typename T>
    T load(const char* at) const {
        std::array<unsigned char, sizeof(T)> bytes;
        std::memcpy(bytes.data(), at, sizeof(T));
        if (m_swap) std::reverse(bytes.begin(), bytes.end());
        return std::bit_cast<T>(bytes);
    }

    // Finite and within float range when used.
    double checked(double v, bool used) const {
        if (std::isfinite(v) && std::abs(v) <= std::numeric_limits<float>::max())
            return v;
        if (used) fail_row("non-finite value");
        return 0.0;
    }

    double ascii_value(PlyType t, bool used) {
        const std::string_view tok = token();
        if (is_integer(t)) {
            long long v = 0;
            if (detail::parse_int(tok, v) != detail::NumberStatus::Ok)
                fail_row("expected an integer, got '" + detail::printable(tok) + "'");
            const auto [lo, hi] = integer_range(t);
            if (v < lo || v > hi)
                fail_row("value " + std::to_string(v) + " out of range of its type");
            return static_cast<double>(v);
        }
        float v = 0.0f;
        switch (detail::parse_float(tok, v)) {
            case detail::NumberStatus::Ok:
                return v;
            case detail::NumberStatus::NotFinite:
                if (used) fail_row("non-finite value '" + detail::printable(tok) + "'");
                return 0.0;
            case detail::NumberStatus::NotNumber:
                break;
        }
        fail_row("expected a number, got '" + detail::printable(tok) + "'");
    }

    [[noreturn]] void truncated() const {
        fail_row("unexpected end of binary PLY data (the file has " +
                 std::to_string(m_text.size()) + " bytes)");
    }

    void read_body() {
        m_swap = binary() && (m_format == PlyFormat::BinaryBig) !=
                                 (std::endian::native == std::endian::big);
        // Reserve no more than the data can hold (at least one byte a value).
        const std::size_t room = m_text.size() - m_pos;
        const PlyElement& vertex = m_elements[*m_vertex_element];
        const PlyElement& face = m_elements[*m_face_element];
        m_vertices.reserve(std::min<std::uint64_t>(vertex.count, room / 3));
        m_faces.reserve(std::min<std::uint64_t>(face.count, room / 4));

        for (std::size_t e = 0; e < m_elements.size(); ++e) {
            m_element = &m_elements[e];
            const bool is_vertex = e == *m_vertex_element, is_face = e == *m_face_element;
            for (m_row = 0; m_row < m_element->count; ++m_row) {
                m_row_offset = m_pos;
                m_row_line = 0;
                Vec3 xyz = Vec3::Zero(), rgb = Vec3::Zero();
                FaceRow row;
                for (const PlyProperty& p : m_element->properties) {
                    if (!p.list) {
                        const double v = value(p.type, p.role != Role::Skip);
                        switch (p.role) {
                            case Role::X:
                            case Role::Y:
                            case Role::Z:
                                xyz[static_cast<int>(p.role) -
                                    static_cast<int>(Role::X)] = static_cast<float>(v);
                                break;
                            case Role::Red:
                            case Role::Green:
                            case Role::Blue:
                                rgb[static_cast<int>(p.role) -
                                    static_cast<int>(Role::Red)] =
                                    static_cast<float>(
                                        p.type == PlyType::UInt8 ? v / 255.0 : v);
                                break;
                            default:
                                break;
                        }
                        continue;
                    }
                    const double n = value(p.count_type, true);
                    if (n < 0 || n > static_cast<double>(kMaxListLength))
                        fail_row("bad list length " +
                                 std::to_string(static_cast<long long>(n)));
                    const auto count = static_cast<std::size_t>(n);
                    if (binary() && (m_text.size() - m_pos) / type_size(p.type) < count)
                        truncated();
                    if (p.role == Role::Indices) {
                        row.first = m_indices.size();
                        row.size = static_cast<std::uint32_t>(count);
                        for (std::size_t i = 0; i < count; ++i)
                            m_indices.push_back(
                                static_cast<long long>(value(p.type, true)));
                    } else if (binary()) {
                        m_pos += count * type_size(p.type);
                    } else {
                        for (std::size_t i = 0; i < count; ++i) value(p.type, false);
                    }
                }
                if ((is_vertex && m_vertex_colours) || (is_face && m_face_colours))
                    if ((rgb.array() < 0.0f).any() || (rgb.array() > 1.0f).any())
                        fail_row("colour outside [0, 1]");
                if (is_vertex) {
                    m_vertices.push_back(xyz);
                    if (m_vertex_colours) m_vertex_rgb.push_back(rgb);
                }
                if (!is_face) continue;
                row.line = m_row_line;
                row.offset = m_row_offset;
                if (m_face_colours) row.colour = colour_index(rgb);
                m_faces.push_back(row);
            }
        }

        // Nothing may follow the last element.
        if (binary()) {
            if (m_pos != m_text.size())
                fail(0, "data after the last element: " +
                            std::to_string(m_text.size() - m_pos) +
                            " bytes from byte offset " + std::to_string(m_pos));
            return;
        }
        while (m_pos < m_text.size() && is_space(m_text[m_pos])) {
            if (m_text[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
        if (m_pos < m_text.size()) fail(m_line, "data after the last element");
    }

    // ------------------------------------------------------------- scene

    Scene build() {
        Scene scene;
        scene.source = m_name;
        std::optional<std::uint32_t> plain;  // the default material, once used
        std::vector<std::int64_t> material_of_colour;
        std::vector<Vec3> verts;
        std::vector<long long> sorted;
        std::vector<std::array<std::uint32_t, 3>> triangles;
        std::vector<std::vector<Vec3>> pieces;
        detail::CoincidentFaces coincident;
        const long long vertex_count = static_cast<long long>(m_vertices.size());
        for (std::size_t k = 0; k < m_faces.size(); ++k) {
            const FaceRow& f = m_faces[k];
            const int line = binary() ? 0 : f.line;
            std::string what = "face " + std::to_string(k);
            if (binary()) what += " (byte offset " + std::to_string(f.offset) + ")";
            const std::span<const long long> ids(m_indices.data() + f.first, f.size);
            if (ids.size() < 3) fail(line, what + " has fewer than 3 vertices");
            for (const long long i : ids)
                if (i < 0 || i >= vertex_count)
                    fail(line, what + ": vertex index " + std::to_string(i) +
                                   " out of range (" + std::to_string(vertex_count) +
                                   " vertices)");
            if (!m_options.repair) {
                sorted.assign(ids.begin(), ids.end());
                std::sort(sorted.begin(), sorted.end());
                const auto repeated = std::adjacent_find(sorted.begin(), sorted.end());
                if (repeated != sorted.end())
                    fail(line,
                         what + ": repeated vertex index " + std::to_string(*repeated));
            }
            verts.clear();
            for (const long long i : ids)
                verts.push_back(m_vertices[static_cast<std::size_t>(i)]);
            const detail::FaceOutcome outcome = detail::clean_polygon(
                verts, nullptr, m_name, line, what, m_options, scene.repairs, triangles);
            if (outcome == detail::FaceOutcome::Dropped) continue;
            pieces.clear();
            if (outcome == detail::FaceOutcome::Whole)
                pieces.push_back(verts);
            else
                for (const auto& t : triangles)
                    pieces.push_back({verts[t[0]], verts[t[1]], verts[t[2]]});

            // The face's material: its colour, its vertices' mean colour (to
            // 1/255), or the default.
            std::int32_t colour = f.colour;
            if (colour < 0 && m_vertex_colours) {
                Vec3 sum = Vec3::Zero();
                for (const long long i : ids) sum += m_vertex_rgb[static_cast<std::size_t>(i)];
                const Vec3 mean = sum / static_cast<float>(ids.size());
                colour = colour_index((mean * 255.0f).array().round() / 255.0f);
            }
            const std::uint32_t material = face_material(scene, colour, plain,
                                                         material_of_colour);
            for (const std::vector<Vec3>& piece : pieces) {
                if (const std::int64_t first =
                        coincident.add(piece, static_cast<std::int64_t>(k));
                    first >= 0) {
                    if (m_options.repair) {
                        ++scene.repairs.duplicate_faces;
                        continue;
                    }
                    const FaceRow& g = m_faces[static_cast<std::size_t>(first)];
                    fail(line,
                         what + " coincides with face " + std::to_string(first) +
                             (binary() ? " (byte offset " + std::to_string(g.offset) + ")"
                                       : " of line " + std::to_string(g.line)) +
                             " (same vertices, same side)");
                }
                if (piece.size() == 3)
                    scene.geometry.add_triangle(piece[0], piece[1], piece[2]);
                else
                    scene.geometry.add_polygon(piece);
                scene.prim_material.push_back(material);
                scene.prim_line.push_back(static_cast<std::uint32_t>(line));
            }
        }
        return scene;
    }

    // The material of colour index `colour` (-1: the default material), made
    // on first use.
    std::uint32_t face_material(Scene& scene, std::int32_t colour,
                                std::optional<std::uint32_t>& plain,
                                std::vector<std::int64_t>& material_of_colour) const {
        if (colour < 0) {
            if (!plain) {
                plain = static_cast<std::uint32_t>(scene.materials.size());
                scene.materials.push_back(detail::default_material());
            }
            return *plain;
        }
        material_of_colour.resize(m_colours.size(), -1);
        std::int64_t& m = material_of_colour[static_cast<std::size_t>(colour)];
        if (m < 0) {
            m = static_cast<std::int64_t>(scene.materials.size());
            Material mat;
            mat.name = "ply-colour-" + std::to_string(colour);
            mat.color = m_colours[static_cast<std::size_t>(colour)];
            // A reflectance of 1 keeps every bit of light, which no solution
            // of a closed scene survives: white becomes kMaxColourReflectance.
            mat.reflectance = mat.color.cwiseMin(kMaxColourReflectance);
            mat.emission = Vec3::Zero();
            scene.materials.push_back(mat);
        }
        return static_cast<std::uint32_t>(m);
    }

    std::string_view m_text;
    const std::string& m_name;
    const LoadOptions& m_options;
    PlyFormat m_format = PlyFormat::Ascii;
    bool m_swap = false;
    std::vector<PlyElement> m_elements;
    std::optional<std::size_t> m_vertex_element, m_face_element;
    bool m_face_colours = false, m_vertex_colours = false;
    int m_header_end = 0;  // line of end_header

    // Reading position.
    std::size_t m_pos = 0;
    int m_line = 0;        // ASCII: line at m_pos
    int m_token_line = 0;  // ASCII: line of the last token read
    const PlyElement* m_element = nullptr;
    std::uint64_t m_row = 0;
    std::size_t m_row_offset = 0;
    int m_row_line = 0;

    std::vector<Vec3> m_vertices;
    std::vector<long long> m_indices;
    std::vector<FaceRow> m_faces;
    std::vector<Vec3> m_vertex_rgb;  // per vertex, with m_vertex_colours
    std::vector<Vec3> m_colours;
    std::map<std::array<float, 3>, std::int32_t> m_colour_of;
};

}  // namespace

Scene load_ply(std::istream& in, const std::string& name, const LoadOptions& options) {
    const std::string text = detail::read_all(in, name);
    return PlyReader(text, name, options).read();
}

}  // namespace lcts
