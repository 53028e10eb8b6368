// `radiosity`: one binary, subcommands solve, render, info and spd.
#include <cstdio>
#include <exception>

#include "lcts/scene/error.h"
#include "radiosity/cmd/commands.h"

int main(int argc, char** argv) {
    CLI::App app{"LCTS Radiosity: hierarchical radiosity with LCTS kd-tree visibility"};
    app.require_subcommand(1);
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
        std::fprintf(stderr, "radiosity: %s\nRun with --help for usage.\n", e.what());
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
