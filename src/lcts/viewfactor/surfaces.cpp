#include "lcts/viewfactor/surfaces.h"

#include <filesystem>
#include <map>

#include "lcts/geometry/footprints.h"
#include "lcts/geometry/polygon.h"
#include "lcts/scene/load_util.h"

namespace lcts {
namespace {

void add_piece(SurfaceSet& set, std::uint32_t surface, std::uint32_t prim,
               std::vector<Vec3> verts) {
    const Vec3d n = newell_normal(verts);
    const double len = n.norm();
    if (!(len > 0.0)) return;
    SurfacePiece piece;
    piece.vertices = std::move(verts);
    piece.normal = n / len;
    piece.area = 0.5 * len;
    piece.prim = prim;
    piece.surface = surface;
    set.surfaces[surface].area += piece.area;
    set.surfaces[surface].pieces.push_back(static_cast<std::uint32_t>(set.pieces.size()));
    set.pieces.push_back(std::move(piece));
}

std::uint32_t name_at(const std::vector<std::uint32_t>& index, std::uint32_t prim) {
    return prim < index.size() ? index[prim] : kNoName;
}

}  // namespace

std::string_view grouping_name(SurfaceGrouping grouping) {
    return name_in(kSurfaceGroupingNames, grouping);
}

std::optional<SurfaceGrouping> parse_grouping(std::string_view name) {
    return parse_in(kSurfaceGroupingNames, name);
}

SurfaceSet make_surfaces(const Scene& scene, SurfaceGrouping grouping) {
    const Geometry& g = scene.geometry;
    const bool ply =
        detail::to_lower(std::filesystem::path(scene.source).extension().string()) ==
        ".ply";
    // What solids resting on a primitive cover is no part of its surface.
    const double tolerance = contact_tolerance(g);
    FootprintFinder finder(g, tolerance);
    SurfaceSet set;
    std::map<std::string, std::uint32_t> surface_of;
    std::map<std::string, int> faces_of;  // faces seen per object/group name
    for (std::uint32_t prim = 0; prim < g.size(); ++prim) {
        const PrimType type = g.type(prim);
        if (type == PrimType::Sphere || type == PrimType::Cone) continue;
        const std::uint32_t obj = name_at(scene.prim_object, prim);
        const std::uint32_t grp = name_at(scene.prim_group, prim);
        const std::string* owner = nullptr;  // the object or group name, if any
        if (grouping == SurfaceGrouping::Group && grp != kNoName)
            owner = &scene.group_names[grp];
        else if (obj != kNoName)
            owner = &scene.object_names[obj];
        else if (grp != kNoName)
            owner = &scene.group_names[grp];
        std::string alone;
        if (owner) {
            alone = *owner + "." + std::to_string(++faces_of[*owner]);
        } else if (ply) {
            alone = "face" + std::to_string(prim);
        } else if (prim < scene.prim_line.size() && scene.prim_line[prim] > 0) {
            alone = "line" + std::to_string(scene.prim_line[prim]);
        } else {
            alone = "prim" + std::to_string(prim);
        }

        std::string name;
        bool merge = true;
        switch (grouping) {
            case SurfaceGrouping::Object:
            case SurfaceGrouping::Group:
                name = owner ? *owner : alone;
                merge = owner != nullptr;
                break;
            case SurfaceGrouping::Material:
                name = scene.material_of(prim).name;
                break;
            case SurfaceGrouping::Polygon:
                name = alone;
                merge = false;
                break;
        }
        auto it = surface_of.find(name);
        if (it != surface_of.end() && !merge) {
            // A standalone name seen before (two primitives on one line).
            for (int k = 2;; ++k) {
                const std::string unique = name + "#" + std::to_string(k);
                if (!surface_of.count(unique)) {
                    name = unique;
                    break;
                }
            }
            it = surface_of.end();
        }
        std::uint32_t surface;
        if (it == surface_of.end()) {
            surface = static_cast<std::uint32_t>(set.surfaces.size());
            surface_of.emplace(name, surface);
            set.surfaces.push_back({name, 0.0, 1.0, {}});
        } else {
            surface = it->second;
        }
        // As few pieces as convexity allows: each piece pair costs a query.
        const Vec3d normal = newell_normal(vertex_loop(g, prim)).normalized();
        for (const std::vector<Vec3d>& p :
             merge_convex_pieces(finder.open_pieces(prim), normal, tolerance)) {
            std::vector<Vec3> v;
            for (const Vec3d& x : p) v.push_back(x.cast<float>());
            add_piece(set, surface, prim, std::move(v));
        }
    }
    // Surfaces whose every piece had zero area are dropped.
    std::vector<Surface> kept;
    std::vector<std::uint32_t> renumber(set.surfaces.size(), 0);
    for (std::size_t s = 0; s < set.surfaces.size(); ++s) {
        renumber[s] = static_cast<std::uint32_t>(kept.size());
        if (!set.surfaces[s].pieces.empty()) kept.push_back(std::move(set.surfaces[s]));
    }
    for (SurfacePiece& p : set.pieces) p.surface = renumber[p.surface];
    set.surfaces = std::move(kept);
    return set;
}

}  // namespace lcts
