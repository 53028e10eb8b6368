// `radiosity scene room --boxes N --seed S -o OUT.obj`: writes generated scenes.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "lcts/scene/error.h"
#include "lcts/util/output_files.h"
#include "radiosity/cmd/commands.h"
#include "scenes/lit/lit_spd.h"
#include "scenes/room/room.h"

namespace radiosity::cmd {
namespace {

struct RoomOptions {
    lcts::scenes::RoomParams params;
    std::string output;
};

struct LitSpdOptions {
    std::string name;
    int size = 0;  // 0: the scene's default size
    std::string output;
};

// The OBJ and the MTL written beside it.
void check_scene_outputs(const std::string& obj) {
    std::filesystem::path mtl = obj;
    mtl.replace_extension(".mtl");
    lcts::check_output_paths({{"-o", obj}, {"its MTL", mtl}}, {});
}

}  // namespace

void add_scene_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand("scene", "Generate benchmark scenes");
    sub->require_subcommand(1);

    auto room = std::make_shared<RoomOptions>();
    CLI::App* room_cmd = sub->add_subcommand(
        "room", "A room with a ceiling light and N boxes and shelf units (OBJ + MTL)");
    room_cmd
        ->add_option("--boxes", room->params.boxes,
                     "Number of objects (every fourth a shelf)")
        ->check(CLI::Range(0, 100000));
    room_cmd->add_option("--seed", room->params.seed, "Placement seed");
    room_cmd
        ->add_option("-o,--output", room->output,
                     "Output OBJ file (the MTL goes beside it)")
        ->required();
    room_cmd->callback([room] {
        check_scene_outputs(room->output);
        lcts::scenes::write_room(room->params, room->output);
        std::cerr << "wrote " << room->output << " ("
                  << lcts::scenes::room_polygon_count(room->params) << " polygons)\n";
    });

    auto lit = std::make_shared<LitSpdOptions>();
    CLI::App* spd_cmd = sub->add_subcommand("spd",
                                            "A polygonal SPD scene (mount, tetra, gears, "
                                            "teapot) with an area light (OBJ + MTL)");
    spd_cmd->add_option("name", lit->name, "SPD scene name")->required();
    spd_cmd->add_option("--size", lit->size, "Size factor (default: the paper's)")
        ->check(CLI::Range(1, 1000));
    spd_cmd
        ->add_option("-o,--output", lit->output,
                     "Output OBJ file (the MTL goes beside it)")
        ->required();
    spd_cmd->callback([lit] {
        const auto scene = lcts::spd::spd_from_name(lit->name);
        if (!scene)
            throw lcts::InputError("", 0, "unknown SPD scene '" + lit->name + "'");
        const int size = lit->size > 0 ? lit->size : lcts::spd::default_size(*scene);
        if (size < lcts::spd::min_size(*scene) || size > lcts::spd::max_size(*scene))
            throw lcts::InputError("", 0,
                                   "--size " + std::to_string(size) + " is out of range");
        check_scene_outputs(lit->output);
        lcts::scenes::write_lit_spd(*scene, size, lit->output);
        std::cerr << "wrote " << lit->output << '\n';
    });
}

}  // namespace radiosity::cmd
