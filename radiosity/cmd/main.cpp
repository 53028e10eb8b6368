// `radiosity`: one binary, subcommands solve, render, info, spd, scene,
// viewfactors and exchange (app.cpp). Parses, runs the chosen subcommand's
// callback, and turns errors into messages and exit statuses.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "lcts/scene/error.h"
#include "radiosity/cmd/commands.h"
#include "radiosity/cmd/suggest.h"

int main(int argc, char** argv) {
    radiosity::cmd::set_command_line(argc, argv);
    CLI::App app{"LCTS Radiosity: hierarchical radiosity with LCTS kd-tree visibility"};
    radiosity::cmd::add_commands(app);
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
