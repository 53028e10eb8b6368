#pragma once
// The subcommands of the `radiosity` tool. Each adds itself to the app and
// parses its options into a typed struct; its callback does the work and
// throws lcts::InputError for bad input (main turns that into exit status 2).

#include <CLI/CLI.hpp>

#include <string>

namespace radiosity::cmd {

/// The command line as typed (arguments joined by spaces), for the stats files.
const std::string& command_line();
void set_command_line(int argc, char** argv);

/// Makes `app` the `radiosity` tool: the --version flag, exactly one
/// subcommand required, and every subcommand below with its options and
/// callback. app.parse() then runs the chosen subcommand's callback.
void add_commands(CLI::App& app);

void add_info_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_solve_command(CLI::App& app);
void add_spd_command(CLI::App& app);
void add_scene_command(CLI::App& app);
void add_viewfactors_command(CLI::App& app);
void add_exchange_command(CLI::App& app);

}  // namespace radiosity::cmd
