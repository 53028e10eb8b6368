#pragma once
// "Did you mean ...?" for mistyped subcommands and options.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace radiosity::cmd {

/// The name of `names` closest to `word` by edit distance (a swap of two
/// neighbouring letters counts one), when it is close enough to be a typo (at
/// most a third of the word's length, at least 1); empty otherwise.
std::string closest_name(const std::string& word, const std::vector<std::string>& names);

/// The one-line message for a command line `args` (without the program name)
/// that `app` could not parse with `error`: "unknown command 'solv' (did you
/// mean 'solve'?)" for a mistyped subcommand, the parser's message with
/// " (did you mean --eps?)" for a mistyped option of the subcommand the line
/// names, else the parser's message.
std::string parse_error_message(const CLI::App& app, const std::vector<std::string>& args,
                                const CLI::ParseError& error);

}  // namespace radiosity::cmd
