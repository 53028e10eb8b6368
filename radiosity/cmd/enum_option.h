#pragma once
// A command-line option whose value is one name of an enum's name table.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "lcts/util/enum_names.h"

namespace radiosity::cmd {

/// Adds option `flags` to `app` that accepts the names of `table` (listed in
/// --help) and stores the named value in `target`, whose current value is the
/// shown default. `table` and `target` must outlive the parse.
template <class Enum, std::size_t N>
CLI::Option* add_enum_option(CLI::App* app, const std::string& flags, Enum& target,
                             const lcts::NameTable<Enum, N>& table,
                             const std::string& help) {
    std::vector<std::string> names;
    for (const auto& entry : table) names.emplace_back(entry.second);
    CLI::Option* opt = app->add_option_function<std::string>(
        flags,
        [&target, &table](const std::string& name) {
            target = *lcts::parse_in(table, name);
        },
        help);
    opt->check(CLI::IsMember(names));
    opt->default_str(std::string(lcts::name_in(table, target)));
    return opt;
}

}  // namespace radiosity::cmd
