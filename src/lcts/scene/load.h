#pragma once
// Scene file loaders: NFF (Haines' Neutral File Format), Wavefront OBJ with MTL
// materials, and PLY (ASCII and binary). All three are parsed here, in one
// pass each.
//
// Every loader either returns a complete scene or throws lcts::InputError naming
// the file and, where the problem is tied to one, the 1-based line. They never
// abort, never print and never loop on bad input.
//
// Validation shared by all formats:
// - every number must be finite (NaN and infinities are rejected);
// - polygons need at least three vertices after consecutive duplicate vertices
//   (including last == first) are dropped;
// - a polygon is degenerate when |Newell normal| <= 1e-10 · s², where s is the
//   largest extent of its bounding box (zero area, collinear or bow-tie input);
// - a polygon is non-planar when some vertex lies farther than 1e-3 · s from the
//   plane through the vertex centroid with the Newell normal;
// - magnitudes stay where the solver's single-precision areas, distances and
//   radiosities cannot overflow: every coordinate of a polygon, sphere or cone
//   within ±1e15, every emission (MTL Ke) channel at most 1e15, and the scene's
//   emitted power Σ max_rgb(Ke) · area at most 1e30 (refused at the line of
//   the face that passes it);
// - exactly coincident polygons are refused: the same vertex positions in the
//   same cyclic order (any starting vertex), i.e. one surface twice facing the
//   same way. The message names the line (PLY binary: face and byte offset) of
//   both. The same vertices in opposite order (the two sides of a thin panel)
//   are allowed.
//
// Tolerant loading (LoadOptions::repair): instead of refusing them, a
// degenerate polygon (fewer than three distinct vertices or zero area) is
// dropped, a non-planar one (of at most 256 vertices) is cut into triangles
// by ear clipping in the plane of its Newell normal, and of exactly coincident polygons the first is
// kept. Each repair is counted in Scene::repairs (consecutive duplicate
// vertices, merged in either mode, too). Everything else still throws.
//
// Orientation: the front of a polygon is the side its vertices run
// counter-clockwise about (right-hand rule), as OBJ, PLY and NFF writers
// produce it; the solver emits and receives on the front only unless the
// material is two-sided (Material::two_sided).
//
// Defaults: a primitive without a material (NFF before any `f`, OBJ before any
// `usemtl`, a PLY face without a colour) gets the material "default": display
// colour and reflectance 0.75 grey, no emission.

#include <filesystem>
#include <functional>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "lcts/scene/error.h"
#include "lcts/scene/scene.h"

namespace lcts {

/// The largest reflectance a PLY colour gives (white, 255 or 1.0, becomes this).
inline constexpr float kMaxColourReflectance = 0.99f;

/// How strictly the loaders read. The default refuses every fault.
struct LoadOptions {
    /// Repair what can be repaired (see above) instead of refusing it.
    bool repair = false;
};

/// Loads a scene file, choosing the format by extension (case-insensitive):
/// `.nff`, `.obj` (with its `mtllib` files, resolved relative to the OBJ's
/// folder) or `.ply`. Any other extension, an unreadable file or malformed
/// content throws InputError. Scene::source is the path as given.
Scene load_scene(const std::filesystem::path& path, const LoadOptions& options = {});

/// Loads several files into one scene: primitives in file order, point
/// lights appended, the first camera found, Scene::files and prim_file set.
/// Materials are kept apart per file (never merged): with more than one file
/// every material, object and group name is prefixed by its file's stem and a
/// colon (`room:wall`). Scene::source is the paths joined by " + ". One path
/// gives exactly load_scene(path).
Scene load_scenes(const std::vector<std::filesystem::path>& paths,
                  const LoadOptions& options = {});

/// The Cornell box of scenes/cornell-box.{obj,mtl}, built into the library:
/// the same scene as loading those files, with Scene::source "cornell-box".
Scene builtin_cornell_box();

/// The text of an OBJ's material library named by a `mtllib` statement, and
/// the name its messages carry.
struct MtlText {
    std::string text;
    std::string name;
};

/// Finds a material library by the name an OBJ file gives it; nullopt when
/// there is none of that name.
using MtlResolver = std::function<std::optional<MtlText>(const std::string& file)>;

/// The resolver that reads `file` relative to folder `dir`.
MtlResolver mtl_files_in(const std::filesystem::path& dir);

/// NFF, read token by token (a record may span lines). `name` is used in error
/// messages and as Scene::source.
/// - `v` block (from, at, up, angle, hither, resolution, in this order) →
///   Scene::camera; `resolution rx ry` keeps rx (the camera is square).
/// - `b r g b` → background; `l x y z [r g b]` → point light (white default).
/// - `f r g b Kd Ks Shine T ior` → material with colour (r,g,b) and reflectance
///   Kd·(r,g,b); identical `f` records share one material. Colours and Kd must
///   lie in [0,1]. Ks, Shine, T and ior are checked to be numbers and dropped.
/// - `s x y z r` (r > 0) → Sphere; `p n` + n vertices → one Polygon primitive
///   (never split, concave allowed); `pp n` + n × (vertex, normal) → Patch
///   (normals non-zero); `c` bx by bz br ax ay az ar → Cone (radii >= 0, not
///   both 0, base != apex; equal radii is a cylinder).
/// - `#` starts a comment to the end of the line.
/// Scene::prim_line holds the line of each primitive's keyword.
Scene load_nff(std::istream& in, const std::string& name,
               const LoadOptions& options = {});

/// Wavefront OBJ (parsed here to keep per-face `usemtl` names and line
/// numbers). Faces keep their polygons: a triangle becomes a Triangle
/// primitive, a face with more vertices one Polygon primitive.
/// Supported: `v`, `f` (v, v/t, v//n, v/t/n, negative indices), `mtllib`,
/// `usemtl`, `o` and `g` (kept as Scene::prim_object / prim_group; the names of
/// a `g` with several are joined by blanks, a bare `g` is group "default",
/// faces before any `o` or `g` have kNoName); ignored: `vt`, `vn`, `vp`, `s`,
/// `l`, `p` and other display statements; free-form geometry is rejected.
/// `mtllib` libraries are found by `resolve`; the rest of the line is taken
/// as one file name first (names with blanks, as OBJ writers produce them)
/// and, when there is no library of that name, as blank-separated names. A
/// missing one throws InputError at the `mtllib` line, an unknown `usemtl`
/// name at its line.
///
/// Camera convention (OBJ has none): a comment line of the form
///   `# camera from X Y Z at X Y Z up X Y Z angle DEG [hither H] [resolution N]`
/// sets Scene::camera, with NFF's angle convention (full angle between the
/// centres of the first and last pixel rows). A comment that starts with
/// `camera from` but does not follow this form throws InputError.
Scene load_obj(std::istream& in, const std::string& name, const MtlResolver& resolve,
               const LoadOptions& options = {});
/// load_obj with the libraries read from folder `mtl_dir`.
Scene load_obj(std::istream& in, const std::string& name,
               const std::filesystem::path& mtl_dir, const LoadOptions& options = {});

/// One MTL file: materials in order of `newmtl`. `Kd` (one or three values in
/// [0,1]) gives colour and reflectance, `Ke` (one or three values >= 0) the
/// emission as radiant exitance. Other statements are ignored. Duplicate
/// names, values outside range and statements before `newmtl` throw.
std::vector<Material> load_mtl(std::istream& in, const std::string& name);

/// PLY, ASCII or binary (either byte order), read in one pass.
/// - Elements may come in any order. `vertex` needs scalar properties x, y, z
///   (any numeric type); `face` needs one integer list `vertex_indices` (or
///   `vertex_index`). Every other property of these two (normals, texture
///   coordinate lists, flags; colours as below) and every other element is read
///   over and dropped.
/// - A face with scalar `red`, `green` and `blue` (uchar 0–255 or float/double
///   in [0, 1]) gets a material of that colour and reflectance (at most
///   kMaxColourReflectance per channel), one per distinct colour, named
///   `ply-colour-N`. Without face colours, vertices with such
///   colours give each face the mean of its vertices' colours. Other faces get
///   the default material.
/// - Thrown: a bad header, a value that does not fit its type, a used value
///   that is not finite (or beyond float range), a list longer than 65 536,
///   a body shorter or longer than the header says, no vertices or no faces,
///   and per face: fewer than 3 vertices, an index out of range, a repeated
///   index, a degenerate or non-planar polygon.
/// Errors in ASCII files carry the line; in binary files (line 0) the message
/// names the element row and its byte offset, e.g. `face 12 (byte offset
/// 1804)`. Scene::prim_line is the face's line (ASCII) or 0 (binary).
Scene load_ply(std::istream& in, const std::string& name,
               const LoadOptions& options = {});

}  // namespace lcts
