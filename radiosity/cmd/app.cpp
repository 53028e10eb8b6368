// The `radiosity` command line: every subcommand on one CLI11 app, and the
// command line as typed for the stats files.
#include <string>

#include "radiosity/cmd/commands.h"

namespace radiosity::cmd {
namespace {
std::string g_command_line;
}

const std::string& command_line() {
    return g_command_line;
}

void set_command_line(int argc, char** argv) {
    g_command_line.clear();
    for (int i = 0; i < argc; ++i) {
        if (i > 0) g_command_line += ' ';
        g_command_line += argv[i];
    }
}

void add_commands(CLI::App& app) {
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("radiosity ") + LCTS_VERSION + "\n");
    // Register subcommands here as they are written.
    add_spd_command(app);
    add_scene_command(app);
    add_info_command(app);
    add_render_command(app);
    add_solve_command(app);
    add_viewfactors_command(app);
    add_exchange_command(app);
}

}  // namespace radiosity::cmd
