// `radiosity spd NAME [--size SF] [-o OUT.nff]`: writes an SPD scene as NFF.
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "lcts/scene/error.h"
#include "lcts/util/output_files.h"
#include "radiosity/cmd/commands.h"
#include "scenes/spd/spd.h"

namespace radiosity::cmd {
namespace {

struct SpdOptions {
    std::string name;
    int size = 0;                       // 0: the scene's default size
    std::optional<std::string> output;  // none: standard output
};

std::string scene_list() {
    std::string list;
    for (const lcts::spd::SpdScene s : lcts::spd::kAllSpdScenes) {
        if (!list.empty()) list += ", ";
        list += lcts::spd::spd_name(s);
    }
    return list;
}

void run_spd(const SpdOptions& opt) {
    const auto scene = lcts::spd::spd_from_name(opt.name);
    if (!scene)  // the validator already refused it; kept for safety
        throw lcts::InputError("", 0, "unknown SPD scene '" + opt.name + "'");
    const int size = opt.size > 0 ? opt.size : lcts::spd::default_size(*scene);
    if (size < lcts::spd::min_size(*scene) || size > lcts::spd::max_size(*scene))
        throw lcts::InputError("", 0,
                               "--size " + std::to_string(size) + " for " + opt.name +
                                   " must be in [" +
                                   std::to_string(lcts::spd::min_size(*scene)) + ", " +
                                   std::to_string(lcts::spd::max_size(*scene)) + "]");
    if (!opt.output) {
        lcts::spd::write_spd(*scene, size, std::cout);
        std::cout.flush();
        return;
    }
    lcts::check_output_paths({{"-o", *opt.output}}, {});
    std::ostringstream out;
    lcts::spd::write_spd(*scene, size, out);
    lcts::write_file_atomically(*opt.output, out.str());
}

}  // namespace

void add_spd_command(CLI::App& app) {
    auto opt = std::make_shared<SpdOptions>();
    CLI::App* sub = app.add_subcommand(
        "spd", "Write one of the eight Standard Procedural Database scenes as NFF");
    sub->add_option("name", opt->name, "Scene: " + scene_list())
        ->required()
        ->check(CLI::Validator(
            [](const std::string& name) {
                return lcts::spd::spd_from_name(name)
                           ? std::string()
                           : "unknown SPD scene '" + name + "' (valid: " + scene_list() +
                                 ")";
            },
            "SCENE", "spd scene"));
    sub->add_option("--size", opt->size,
                    "Size factor SF (default: the paper's size for the scene)")
        ->check(CLI::Range(1, 1000));
    sub->add_option("-o,--output", opt->output, "Output NFF file (default: stdout)");
    sub->callback([opt] { run_spd(*opt); });
}

}  // namespace radiosity::cmd
