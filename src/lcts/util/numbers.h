#pragma once
// Numbers given on a command line: parsed whole, finite and in range, with
// one-line messages that print numbers readably. Used by every tool.

#include <string>

namespace lcts {

/// `x` for a message: at most 6 significant digits ("0.2", "1e+300",
/// "1.79769e+308"), never hundreds of digits.
std::string readable_number(double x);

/// Which end of a range is allowed.
enum class Bound { inclusive, exclusive };

/// Parses the whole of `text` as a finite number in [lo, hi] (the low end
/// excluded with Bound::exclusive). Throws std::invalid_argument with one
/// line otherwise: "expected a finite number, got 'nan'", "1e+300 is outside
/// [0.2, 10]", or with hi the largest double "0 is not above 0" (numbers as
/// readable_number() prints them).
double parse_finite(const std::string& text, double lo, double hi,
                    Bound low = Bound::inclusive);

/// The user's text for a message, quoted, shortened when long.
std::string quoted_text(const std::string& text);

}  // namespace lcts
