#pragma once
// Scene file loaders: NFF (Haines' Neutral File Format), Wavefront OBJ with MTL
// materials, and PLY (ASCII and binary, read through OpenMesh).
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
//   plane through the vertex centroid with the Newell normal.
//
// Defaults: a primitive without a material (NFF before any `f`, OBJ before any
// `usemtl`, every PLY face) gets the material "default": display colour and
// reflectance 0.75 grey, no emission.

#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include "lcts/scene/error.h"
#include "lcts/scene/scene.h"

namespace lcts {

/// Loads a scene file, choosing the format by extension (case-insensitive):
/// `.nff`, `.obj` (with its `mtllib` files, resolved relative to the OBJ's
/// folder) or `.ply`. Any other extension, an unreadable file or malformed
/// content throws InputError. Scene::source is the path as given.
Scene load_scene(const std::filesystem::path& path);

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
Scene load_nff(std::istream& in, const std::string& name);

/// Wavefront OBJ (parsed here, not by OpenMesh, to keep per-face `usemtl`
/// names and line numbers). Faces keep their polygons: a triangle becomes a
/// Triangle primitive, a face with more vertices one Polygon primitive.
/// Supported: `v`, `f` (v, v/t, v//n, v/t/n, negative indices), `mtllib`,
/// `usemtl`, `o` and `g` (kept as Scene::prim_object / prim_group; the names of
/// a `g` with several are joined by blanks, a bare `g` is group "default",
/// faces before any `o` or `g` have kNoName); ignored: `vt`, `vn`, `vp`, `s`,
/// `l`, `p` and other display statements; free-form geometry is rejected.
/// `mtllib` files are opened relative to `mtl_dir`; a missing one throws
/// InputError at the `mtllib` line, an unknown `usemtl` name at its line.
///
/// Camera convention (OBJ has none): a comment line of the form
///   `# camera from X Y Z at X Y Z up X Y Z angle DEG [hither H] [resolution N]`
/// sets Scene::camera, with NFF's angle convention (full angle between the
/// centres of the first and last pixel rows). A comment that starts with
/// `camera from` but does not follow this form throws InputError.
Scene load_obj(std::istream& in, const std::string& name,
               const std::filesystem::path& mtl_dir);

/// One MTL file: materials in order of `newmtl`. `Kd` (one or three values in
/// [0,1]) gives colour and reflectance, `Ke` (one or three values >= 0) the
/// emission as radiant exitance. Other statements are ignored. Duplicate
/// names, values outside range and statements before `newmtl` throw.
std::vector<Material> load_mtl(std::istream& in, const std::string& name);

/// PLY, ASCII or binary, read through OpenMesh after a header and size check
/// done here (so truncated or oversized bodies are rejected before OpenMesh
/// sees them). Every face gets the default material; faces OpenMesh refuses
/// (repeated or out-of-range vertex indices), an empty face list, non-finite
/// coordinates and degenerate or non-planar faces throw. Line numbers are not
/// available for PLY bodies (errors carry line 0, or the header line).
Scene load_ply(std::istream& in, const std::string& name);

}  // namespace lcts
