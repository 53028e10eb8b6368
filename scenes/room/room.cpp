#include "scenes/room/room.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lcts/geometry/vec.h"
#include "lcts/util/output_files.h"

namespace lcts::scenes {
namespace {

constexpr float kHeight = 3.0f;
constexpr float kShelfHeight = 2.0f;
// Spacing of the ceiling lights, metres.
constexpr float kLightPitch = 12.0f;

struct Quad {
    std::array<Vec3, 4> v;
    int material;
};

// Materials, in MTL order.
enum MaterialId { kWall, kFloor, kLight, kWood, kFirstBox };
constexpr int kBoxColours = 6;

// An oriented box: centre of its bottom face, half extents, rotation about y.
struct Footprint {
    float x, z, radius;
};

// A box of half extents (hx, hy, hz) whose bottom centre is `base`, rotated by
// `angle` about y; normals outward. A box standing on the floor (base.y == 0)
// has no bottom face (the floor closes it); a raised one is closed below.
// Without `x_ends` it has no ±x faces (a board whose ends lie in the faces of
// the panels that hold it).
void add_box(const Vec3& base, float hx, float hy, float hz, float angle, int material,
             bool x_ends, std::vector<Quad>& quads) {
    const float c = std::cos(angle), s = std::sin(angle);
    auto corner = [&](float sx, float sy, float sz) {
        const float x = sx * hx, z = sz * hz;
        return Vec3(base.x() + c * x + s * z, base.y() + (sy > 0 ? 2.0f * hy : 0.0f),
                    base.z() - s * x + c * z);
    };
    // Counter-clockwise seen from outside.
    quads.push_back(
        {{corner(-1, 1, -1), corner(-1, 1, 1), corner(1, 1, 1), corner(1, 1, -1)},
         material});  // top
    quads.push_back(
        {{corner(-1, -1, 1), corner(1, -1, 1), corner(1, 1, 1), corner(-1, 1, 1)},
         material});  // +z
    quads.push_back(
        {{corner(1, -1, -1), corner(-1, -1, -1), corner(-1, 1, -1), corner(1, 1, -1)},
         material});  // -z
    if (x_ends) {
        quads.push_back(
            {{corner(1, -1, 1), corner(1, -1, -1), corner(1, 1, -1), corner(1, 1, 1)},
             material});  // +x
        quads.push_back(
            {{corner(-1, -1, -1), corner(-1, -1, 1), corner(-1, 1, 1), corner(-1, 1, -1)},
             material});  // -x
    }
    if (base.y() > 0.0f)
        quads.push_back(
            {{corner(-1, -1, -1), corner(1, -1, -1), corner(1, -1, 1), corner(-1, -1, 1)},
             material});  // bottom
}

struct Room {
    float width, depth;
    std::vector<Quad> quads;
};

Room build_room(const RoomParams& params) {
    if (params.boxes < 0 || params.boxes > 100000)
        throw std::invalid_argument("--boxes must be in [0, 100000]");
    Room room;
    // About 1.5 m² of floor per object keeps the room cluttered but placeable.
    const float area = std::max(24.0f, 1.5f * static_cast<float>(params.boxes));
    room.width = std::sqrt(area * 4.0f / 3.0f);
    room.depth = area / room.width;
    const float w = room.width, d = room.depth, h = kHeight;

    // Floor, walls and ceiling face into the room: counter-clockwise seen from
    // inside. The lights (4% of the ceiling, facing down) are set into the
    // ceiling: one panel centred in each cell of a grid of about kLightPitch
    // metres, the ceiling around them a (2k + 1) × (2k' + 1) grid of quads, so
    // that the room is closed and has no T-junction.
    room.quads.push_back(
        {{Vec3(0, 0, 0), Vec3(0, 0, d), Vec3(w, 0, d), Vec3(w, 0, 0)}, kFloor});  // +y
    room.quads.push_back(
        {{Vec3(0, 0, 0), Vec3(0, h, 0), Vec3(0, h, d), Vec3(0, 0, d)}, kWall});  // +x
    room.quads.push_back(
        {{Vec3(w, 0, 0), Vec3(w, 0, d), Vec3(w, h, d), Vec3(w, h, 0)}, kWall});  // -x
    room.quads.push_back(
        {{Vec3(0, 0, 0), Vec3(w, 0, 0), Vec3(w, h, 0), Vec3(0, h, 0)}, kWall});  // +z
    room.quads.push_back(
        {{Vec3(0, 0, d), Vec3(0, h, d), Vec3(w, h, d), Vec3(w, 0, d)}, kWall});  // -z
    // Grid lines of one axis of length `len`: per light cell its panel's two
    // edges (a fifth of the cell, centred), and both ends.
    auto ceiling_lines = [](float len) {
        const int cells = std::max(1, static_cast<int>(std::lround(len / kLightPitch)));
        const float pitch = len / static_cast<float>(cells);
        std::vector<float> lines{0.0f};
        for (int c = 0; c < cells; ++c) {
            const float centre = (static_cast<float>(c) + 0.5f) * pitch;
            lines.push_back(centre - 0.1f * pitch);
            lines.push_back(centre + 0.1f * pitch);
        }
        lines.push_back(len);
        return lines;
    };
    const std::vector<float> xs = ceiling_lines(w), zs = ceiling_lines(d);
    for (std::size_t i = 0; i + 1 < xs.size(); ++i)
        for (std::size_t j = 0; j + 1 < zs.size(); ++j)
            room.quads.push_back(
                {{Vec3(xs[i], h, zs[j]), Vec3(xs[i + 1], h, zs[j]),
                  Vec3(xs[i + 1], h, zs[j + 1]), Vec3(xs[i], h, zs[j + 1])},
                 i % 2 == 1 && j % 2 == 1 ? kLight : kWall});  // -y

    // Objects: rejection sampling of non-overlapping footprints.
    std::mt19937 rng(params.seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    // Placed footprints by cell of a grid of kPlacementCell metres: two that
    // overlap (radii <= 0.73 m, 2 cm apart) lie in neighbouring cells.
    constexpr float kPlacementCell = 1.5f;
    const int cells_x = static_cast<int>(w / kPlacementCell) + 1;
    const int cells_z = static_cast<int>(d / kPlacementCell) + 1;
    std::vector<std::vector<Footprint>> placed(
        static_cast<std::size_t>(cells_x * cells_z));
    auto cell_of = [&](float x, float z) {
        return std::pair{
            std::clamp(static_cast<int>(x / kPlacementCell), 0, cells_x - 1),
            std::clamp(static_cast<int>(z / kPlacementCell), 0, cells_z - 1)};
    };
    auto free_place = [&](const Footprint& f) {
        const auto [cx, cz] = cell_of(f.x, f.z);
        for (int gx = std::max(0, cx - 1); gx <= std::min(cells_x - 1, cx + 1); ++gx)
            for (int gz = std::max(0, cz - 1); gz <= std::min(cells_z - 1, cz + 1); ++gz)
                for (const Footprint& g :
                     placed[static_cast<std::size_t>(gz * cells_x + gx)]) {
                    const float dx = f.x - g.x, dz = f.z - g.z;
                    if (dx * dx + dz * dz <
                        (f.radius + g.radius + 0.02f) * (f.radius + g.radius + 0.02f))
                        return false;
                }
        return true;
    };
    for (int i = 0; i < params.boxes; ++i) {
        const bool shelf = i % 4 == 3;
        const float hx = shelf ? 0.4f + 0.3f * unit(rng) : 0.1f + 0.3f * unit(rng);
        const float hz = shelf ? 0.15f + 0.05f * unit(rng) : 0.1f + 0.3f * unit(rng);
        const float hy = shelf ? 0.5f * kShelfHeight : 0.1f + 0.5f * unit(rng);
        const float radius = std::sqrt(hx * hx + hz * hz);
        const float angle = 2.0f * std::numbers::pi_v<float> * unit(rng);
        const int colour = kFirstBox + static_cast<int>(rng() % kBoxColours);
        Footprint f{};
        bool ok = false;
        for (int attempt = 0; attempt < 1000 && !ok; ++attempt) {
            f = {radius + 0.05f + (w - 2 * radius - 0.1f) * unit(rng),
                 radius + 0.05f + (d - 2 * radius - 0.1f) * unit(rng), radius};
            ok = free_place(f);
        }
        if (!ok) continue;  // no free place found: the object is left out
        const auto [cx, cz] = cell_of(f.x, f.z);
        placed[static_cast<std::size_t>(cz * cells_x + cx)].push_back(f);
        const Vec3 base(f.x, 0.0f, f.z);
        if (!shelf) {
            add_box(base, hx, hy, hz, angle, colour, true, room.quads);
            continue;
        }
        // Shelf unit: two side panels and four boards between them, whose ends
        // lie in the panels' inner faces (which close them).
        const float panel = 0.02f, board = 0.015f;
        const float c = std::cos(angle), s = std::sin(angle);
        auto offset = [&](float x) {
            return Vec3(base.x() + c * x, 0.0f, base.z() - s * x);
        };
        add_box(offset(-hx + panel), panel, hy, hz, angle, kWood, true, room.quads);
        add_box(offset(hx - panel), panel, hy, hz, angle, kWood, true, room.quads);
        for (int b = 0; b < 4; ++b) {
            Vec3 at = base;
            at.y() = 0.05f + b * (kShelfHeight - 0.1f) / 3.0f;
            add_box(at, hx - 2 * panel, board, hz, angle, colour, false, room.quads);
        }
    }
    return room;
}

void write_mtl(std::ostream& out) {
    out << "# Materials of the cluttered room: Kd is diffuse reflectance, Ke emission\n"
           "# (radiant exitance).\n"
           "newmtl wall\nKd 0.70 0.70 0.68\n\n"
           "newmtl floor\nKd 0.45 0.38 0.30\n\n"
           "newmtl light\nKd 0.78 0.78 0.78\nKe 40 36 30\n\n"
           "newmtl wood\nKd 0.55 0.40 0.25\n\n";
    const std::array<Vec3, kBoxColours> colours{
        Vec3(0.63f, 0.10f, 0.08f), Vec3(0.12f, 0.45f, 0.12f), Vec3(0.15f, 0.20f, 0.60f),
        Vec3(0.70f, 0.60f, 0.15f), Vec3(0.50f, 0.50f, 0.50f), Vec3(0.60f, 0.30f, 0.50f)};
    for (int i = 0; i < kBoxColours; ++i)
        out << "newmtl box" << i << "\nKd " << colours[i].x() << ' ' << colours[i].y()
            << ' ' << colours[i].z() << "\n\n";
}

std::string material_name(int id) {
    switch (id) {
        case kWall:
            return "wall";
        case kFloor:
            return "floor";
        case kLight:
            return "light";
        case kWood:
            return "wood";
        default:
            return "box" + std::to_string(id - kFirstBox);
    }
}

}  // namespace

int room_polygon_count(const RoomParams& params) {
    return static_cast<int>(build_room(params).quads.size());
}

void write_room(const RoomParams& params, const std::filesystem::path& obj_path) {
    const Room room = build_room(params);
    std::filesystem::path mtl_path = obj_path;
    mtl_path.replace_extension(".mtl");
    // The OBJ and its MTL are committed together.
    OutputFiles files;

    {
        std::ostringstream out;
        write_mtl(out);
        files.stage(mtl_path, out.str());
    }
    {
        std::ostringstream out;
        out.precision(7);
        out << "# Cluttered room: " << params.boxes << " objects, seed " << params.seed
            << ", " << room.quads.size() << " polygons.\n";
        // Camera in a corner near the ceiling, looking at the far corner's floor.
        out << "# camera from " << 0.3f << ' ' << 0.8f * kHeight << ' ' << 0.3f << " at "
            << room.width * 0.7f << ' ' << 0.0f << ' ' << room.depth * 0.7f
            << " up 0 1 0 angle 70\n";
        out << "mtllib " << mtl_path.filename().string() << "\n";
        for (const Quad& q : room.quads)
            for (const Vec3& v : q.v)
                out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
        int current = -1;
        for (size_t i = 0; i < room.quads.size(); ++i) {
            if (room.quads[i].material != current) {
                current = room.quads[i].material;
                out << "usemtl " << material_name(current) << '\n';
            }
            const size_t b = 4 * i + 1;
            out << "f " << b << ' ' << b + 1 << ' ' << b + 2 << ' ' << b + 3 << '\n';
        }
        files.stage(obj_path, out.str());
    }
    files.commit();
}

}  // namespace lcts::scenes
