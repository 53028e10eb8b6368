#pragma once
// Named surfaces of a scene for view factors: each surface is a set of convex
// planar pieces cut from the scene's triangles and polygons, grouped by OBJ
// object, OBJ group, material or one surface per input polygon.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lcts/scene/scene.h"
#include "lcts/util/enum_names.h"

namespace lcts {

/// How primitives are grouped into surfaces.
enum class SurfaceGrouping : std::uint8_t {
    Object,    ///< OBJ `o` name (else the `g` name, else one per primitive)
    Group,     ///< OBJ `g` name (else the `o` name, else one per primitive)
    Material,  ///< material name
    Polygon,   ///< one surface per input triangle or polygon
};

/// The names of the groupings on the command line.
inline constexpr NameTable<SurfaceGrouping, 4> kSurfaceGroupingNames{{
    {SurfaceGrouping::Object, "object"},
    {SurfaceGrouping::Group, "group"},
    {SurfaceGrouping::Material, "material"},
    {SurfaceGrouping::Polygon, "polygon"},
}};

/// "object", "group", "material", "polygon".
std::string_view grouping_name(SurfaceGrouping grouping);
/// The grouping called `name`, or nullopt.
std::optional<SurfaceGrouping> parse_grouping(std::string_view name);

/// A convex planar piece of a surface: 3 or more vertices counter-clockwise
/// about `normal` (the front side, which emits and receives), on scene
/// primitive `prim`.
struct SurfacePiece {
    std::vector<Vec3> vertices;
    Vec3d normal = Vec3d::UnitZ();  ///< unit
    double area = 0.0;
    std::uint32_t prim = kNoPrimitive;
    std::uint32_t surface = 0;  ///< index into SurfaceSet::surfaces
};

/// A named surface: the union of its pieces.
struct Surface {
    std::string name;
    double area = 0.0;  ///< its pieces' areas and the areas of its contacts' `a` sides
    double emissivity = 1.0;            ///< from the input where it has one (.vs3)
    std::vector<std::uint32_t> pieces;  ///< indices into SurfaceSet::pieces
};

/// An exchange that no ray carries: surface `a` covered over `exchange_area`
/// by surface `b` facing it at no distance (a View3D mask on its base), so
/// that A_a F_ab and A_b F_ba both gain `exchange_area`.
struct SurfaceContact {
    std::size_t a = 0, b = 0;
    double exchange_area = 0.0;
};

struct SurfaceSet {
    std::vector<Surface> surfaces;
    std::vector<SurfacePiece> pieces;
    std::vector<SurfaceContact> contacts;
};

/// The surfaces of `scene` under `grouping`, in order of first appearance of
/// each name. A primitive standing alone (polygon grouping, or no object or
/// group name) is called "NAME.k" for the k-th face (from 1) of a named OBJ
/// object or group, else "faceK" for PLY face K (from 0), "lineN" for the
/// primitive on source line N (NFF, OBJ), or "primK" for primitive id K. A
/// primitive's pieces are FootprintFinder::open_pieces (tolerance 1e-6 × the
/// scene's extent): triangles and convex polygons are one piece each, concave
/// polygons are ear-clipped, and what solids resting on a primitive cover (the
/// floor under a box without a bottom) is cut out, so a surface's area is the
/// area that radiates; the pieces are then merged where convexity allows
/// (merge_convex_pieces). Spheres and cones belong to no surface (they only
/// occlude). Names are unique: a repeated name gets "#2", "#3"... (polygon
/// grouping only; other groupings merge equal names).
SurfaceSet make_surfaces(const Scene& scene, SurfaceGrouping grouping);

}  // namespace lcts
