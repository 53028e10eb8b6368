#include "lcts/util/numbers.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace lcts {

std::string quoted_text(const std::string& text) {
    if (text.size() <= 24) return "'" + text + "'";
    return "'" + text.substr(0, 20) + "...' (" + std::to_string(text.size()) +
           " characters)";
}

std::string readable_number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

double parse_finite(const std::string& text, double lo, double hi, Bound low) {
    const char* begin = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(begin, &end);
    const bool parsed = !text.empty() && end != begin && *end == '\0';
    if (!parsed || !std::isfinite(x) || (errno == ERANGE && std::abs(x) > 1.0))
        throw std::invalid_argument("expected a finite number, got " + quoted_text(text));
    const bool low_ok = low == Bound::exclusive ? x > lo : x >= lo;
    if (low_ok && x <= hi) return x;
    if (hi >= std::numeric_limits<double>::max())  // no upper end to speak of
        throw std::invalid_argument(readable_number(x) + " is not " +
                                    (low == Bound::exclusive ? "above " : "at least ") +
                                    readable_number(lo));
    throw std::invalid_argument(readable_number(x) + " is outside " +
                                (low == Bound::exclusive ? "(" : "[") +
                                readable_number(lo) + ", " + readable_number(hi) + "]");
}

}  // namespace lcts
