#pragma once
// One name table per enum, used both to print and to parse its values.

#include <array>
#include <optional>
#include <string_view>
#include <utility>

namespace lcts {

/// The names of an enum's values, in the order --help lists them.
template <class Enum, std::size_t N>
using NameTable = std::array<std::pair<Enum, std::string_view>, N>;

/// The name of `value` in `table` ("unknown" when it has none).
template <class Enum, std::size_t N>
constexpr std::string_view name_in(const NameTable<Enum, N>& table, Enum value) {
    for (const auto& [v, name] : table)
        if (v == value) return name;
    return "unknown";
}

/// The value named `name` in `table`, or nullopt.
template <class Enum, std::size_t N>
constexpr std::optional<Enum> parse_in(const NameTable<Enum, N>& table,
                                       std::string_view name) {
    for (const auto& [v, n] : table)
        if (n == name) return v;
    return std::nullopt;
}

}  // namespace lcts
