#pragma once
// CLI11 checks of the project's option values, with one-line messages.

#include <CLI/CLI.hpp>

#include <limits>
#include <stdexcept>
#include <string>

#include "lcts/util/memory.h"
#include "lcts/util/numbers.h"

namespace radiosity::cmd {

// A check for finite numbers greater than 0, or from 0 on with `zero_allowed`
// (CLI11's number checks let "nan" and "" through).
inline CLI::Validator finite_number(bool zero_allowed) {
    return CLI::Validator(
        [zero_allowed](const std::string& text) -> std::string {
            try {
                lcts::parse_finite(
                    text, 0.0, std::numeric_limits<double>::max(),
                    zero_allowed ? lcts::Bound::inclusive : lcts::Bound::exclusive);
            } catch (const std::invalid_argument& e) {
                return e.what();
            }
            return {};
        },
        zero_allowed ? "NUMBER>=0" : "NUMBER>0");
}

// A check for memory sizes (lcts::parse_memory_size).
inline CLI::Validator memory_size() {
    return CLI::Validator(
        [](const std::string& text) -> std::string {
            try {
                lcts::parse_memory_size(text);
            } catch (const std::invalid_argument& e) {
                return e.what();
            }
            return {};
        },
        "SIZE");
}

}  // namespace radiosity::cmd
