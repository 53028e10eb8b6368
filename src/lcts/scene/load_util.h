#pragma once
// Helpers shared by the scene loaders (not part of the public API).

#include <array>
#include <cstdint>
#include <istream>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "lcts/scene/error.h"
#include "lcts/scene/load.h"
#include "lcts/scene/scene.h"

namespace lcts::detail {

/// Result of parsing one numeric token.
enum class NumberStatus { Ok, NotNumber, NotFinite };

/// Parses the whole token as a float (an optional leading '+' is allowed).
/// Values that overflow float, NaN and infinities give NotFinite.
NumberStatus parse_float(std::string_view token, float& out);
/// Parses the whole token as a decimal integer in [-2^62, 2^62].
NumberStatus parse_int(std::string_view token, long long& out);

/// Reads the rest of the stream; throws InputError(name, 0, ...) on a read error.
std::string read_all(std::istream& in, const std::string& name);

/// The material given to primitives without one (0.75 grey, no emission).
Material default_material();

/// The most vertices of a non-planar face that a tolerant load cuts into
/// triangles (ear clipping is up to cubic in the count).
constexpr std::size_t kMaxRepairedVertices = 256;

/// What clean_polygon made of a face.
enum class FaceOutcome {
    Whole,      ///< keep the polygon as it is
    Triangles,  ///< non-planar: keep the triangles written to `triangles`
    Dropped,    ///< degenerate (fewer than 3 distinct vertices or zero area)
};

/// Drops consecutive duplicate vertices (and their normals, when `normals` is
/// not null) including last == first, counting them in
/// repairs.merged_vertices, then checks the polygon as documented in load.h:
/// at least three vertices, coordinates within kMaxCoordinate, not degenerate,
/// planar; patch normals non-zero. Without options.repair every fault throws
/// InputError(file, line, ...) naming the problem (messages start with
/// `what`). With it, a degenerate face is Dropped and a non-planar one is cut
/// by ear clipping in the plane of its Newell normal into Triangles (index
/// triples into `verts`; Dropped when no triangle has area), each counted in
/// `repairs`; coordinates, normals and non-planar faces of more than
/// kMaxRepairedVertices vertices still throw.
FaceOutcome clean_polygon(std::vector<Vec3>& verts, std::vector<Vec3>* normals,
                          const std::string& file, int line, const std::string& what,
                          const LoadOptions& options, LoadRepairs& repairs,
                          std::vector<std::array<std::uint32_t, 3>>& triangles);

/// The strict form of clean_polygon: every fault throws (used where no repair
/// applies); returns nothing as the face is always kept whole.
void clean_polygon(std::vector<Vec3>& verts, std::vector<Vec3>* normals,
                   const std::string& file, int line,
                   const std::string& what = "polygon");

/// Magnitude limits of load.h: with |coordinate| <= 1e15 every area and squared
/// distance stays below 1.2e31, with emission <= 1e15 every radiosity, and with
/// the scene's power Σ max_rgb(E)·A <= 1e30 every power sum, all finite in
/// float with at least a factor 1e7 to spare.
constexpr float kMaxCoordinate = 1e15f;
constexpr float kMaxEmission = 1e15f;
constexpr double kMaxPower = 1e30;

/// Throws InputError(file, line, what + ...) when a component of `v` exceeds
/// kMaxCoordinate in magnitude.
void check_coordinates(const Vec3& v, const std::string& file, int line,
                       const std::string& what);

/// Throws InputError at the line of the emitting primitive (Scene::prim_line)
/// where the running sum Σ max_rgb(emission)·area over the scene's triangles
/// and polygons first exceeds kMaxPower.
void check_emitted_power(const Scene& scene, const std::string& file);

/// Finds exactly coincident polygons: the same vertex positions in the same
/// cyclic order, from any starting vertex (one surface facing one way twice).
/// Polygons of opposite winding (the two sides of a thin panel) differ.
class CoincidentFaces {
  public:
    /// Records polygon `id`, or returns the id of an earlier coincident one
    /// (then nothing is recorded); -1 when there is none.
    std::int64_t add(std::span<const Vec3> verts, std::int64_t id);

  private:
    struct Entry {
        std::int64_t id;
        std::size_t first;
        std::size_t count;
    };
    std::unordered_multimap<std::uint64_t, Entry> m_entries;
    std::vector<Vec3> m_pool;  // the recorded polygons, each from its canonical start
};

/// Splits at ASCII whitespace; no empty tokens.
std::vector<std::string_view> split_words(std::string_view line);

/// Calls `fn(line_text, line_number)` for every line of `text` (1-based, any
/// trailing '\r' removed). Lines are not joined; OBJ/MTL line continuation
/// with a trailing backslash is not supported.
template <typename Fn>
void for_each_line(std::string_view text, Fn&& fn) {
    int number = 1;
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        fn(line, number);
        ++number;
        pos = end + 1;
    }
}

/// At most 40 characters of a token for messages, control bytes shown as '?'.
std::string printable(std::string_view token);

/// ASCII lower-case copy.
std::string to_lower(std::string_view s);

}  // namespace lcts::detail
