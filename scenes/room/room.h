#pragma once
// A parameterised cluttered room for visibility benchmarks: a closed box room
// with a ceiling light and N boxes and shelf units standing on the floor.

#include <cstdint>
#include <filesystem>

namespace lcts::scenes {

struct RoomParams {
    int boxes = 20;          ///< number of objects (every fourth is a shelf unit)
    std::uint32_t seed = 1;  ///< placement and colour seed
};

/// Input polygons the room will have for `params` (walls, light, objects).
int room_polygon_count(const RoomParams& params);

/// Writes the room as `obj_path` plus a sibling `.mtl` (same stem). The room is
/// 3 m high; its floor is w × d with w · d = max(24, 1.5 · boxes) m² and
/// w / d = 4 / 3; objects are placed at random without overlapping another
/// (one that finds no free place in 1000 tries is left out: up to 2 % of
/// them) and rotated about the vertical axis. Floor, ceiling and walls face
/// into the room, every object's faces outward, all counter-clockwise seen
/// from the free space. Every solid is closed: objects standing on the floor
/// have no bottom face (the floor closes them), raised ones (shelf boards)
/// have one; a shelf board has no end faces (its side panels close it).
/// All faces are convex quads. The lights, facing down, are set into the
/// ceiling: the floor plan is cut into k × k' cells of about 12 m (k, k' >= 1;
/// one cell up to 18 m wide) and each cell's centre fifth along both axes is a
/// light, 4% of the ceiling in all, the ceiling around them a grid of
/// (2k + 1) × (2k' + 1) quads (3 × 3 with the light in the centre up to 161
/// objects). Both files are written atomically. Throws
/// std::invalid_argument for boxes < 0 or > 100000.
void write_room(const RoomParams& params, const std::filesystem::path& obj_path);

}  // namespace lcts::scenes
