#pragma once
// A command-line option whose value is one name of an enum's name table.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "lcts/util/enum_names.h"

namespace radiosity::cmd {

/// Adds option `flags` to `app` that accepts the names of `table` (listed in
/// --help) and calls `store` with the named value.
template <class Enum, std::size_t N, class Store>
CLI::Option* add_enum_option_function(CLI::App* app, const std::string& flags,
                                      const lcts::NameTable<Enum, N>& table,
                                      const std::string& help, Store store) {
    std::vector<std::string> names;
    for (const auto& entry : table) names.emplace_back(entry.second);
    CLI::Option* opt = app->add_option_function<std::string>(
        flags, [&table, store](const std::string& name) { store(*lcts::parse_in(table, name)); },
        help);
    opt->check(CLI::IsMember(names));
    return opt;
}

/// Adds option `flags` to `app` that accepts the names of `table` (listed in
/// --help) and stores the named value in `target`, whose current value is the
/// shown default. `table` and `target` must outlive the parse.
template <class Enum, std::size_t N>
CLI::Option* add_enum_option(CLI::App* app, const std::string& flags, Enum& target,
                             const lcts::NameTable<Enum, N>& table,
                             const std::string& help) {
    CLI::Option* opt = add_enum_option_function(app, flags, table, help,
                                                [&target](Enum e) { target = e; });
    opt->default_str(std::string(lcts::name_in(table, target)));
    return opt;
}

/// As above for an option without a default: `target` stays empty unless the
/// option is given.
template <class Enum, std::size_t N>
CLI::Option* add_enum_option(CLI::App* app, const std::string& flags,
                             std::optional<Enum>& target,
                             const lcts::NameTable<Enum, N>& table,
                             const std::string& help) {
    return add_enum_option_function(app, flags, table, help,
                                    [&target](Enum e) { target = e; });
}

}  // namespace radiosity::cmd
