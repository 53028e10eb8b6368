// `radiosity`: one binary, subcommands solve, render, info and spd.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "lcts/scene/error.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/suggest.h"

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

}  // namespace radiosity::cmd

int main(int argc, char** argv) {
    radiosity::cmd::set_command_line(argc, argv);
    CLI::App app{"LCTS Radiosity: hierarchical radiosity with LCTS kd-tree visibility"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("radiosity ") + LCTS_VERSION + "\n");
    // Register subcommands here as they are written (see commands.h).
    radiosity::cmd::add_spd_command(app);
    radiosity::cmd::add_scene_command(app);
    radiosity::cmd::add_info_command(app);
    radiosity::cmd::add_render_command(app);
    radiosity::cmd::add_solve_command(app);
    radiosity::cmd::add_viewfactors_command(app);
    radiosity::cmd::add_exchange_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help and friends
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        const std::string message = radiosity::cmd::parse_error_message(
            app, std::vector<std::string>(argv + 1, argv + argc), e);
        std::fprintf(stderr, "radiosity: %s\nRun with --help for usage.\n",
                     message.c_str());
        return 2;
    } catch (const lcts::InputError& e) {
        std::fprintf(stderr, "radiosity: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "radiosity: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
