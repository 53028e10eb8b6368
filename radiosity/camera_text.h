#pragma once
// The camera of the command lines (`radiosity render --camera`,
// `radiosity-view --camera`) and of the solution file's `camera` field data:
// ten numbers "fx,fy,fz,ax,ay,az,ux,uy,uz,angle" — from, at, up (need not be
// orthogonal to the view direction) and the full view angle in degrees (NFF's
// convention). One parser for all; depends on nothing.

#include <array>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

namespace radiosity {

struct CameraValues {
    std::array<double, 3> from{0, 0, 0};
    std::array<double, 3> at{0, 0, 1};
    std::array<double, 3> up{0, 1, 0};
    double angle = 45.0;  ///< degrees, in (0, 180)
};

/// Why `c` is no usable camera (from == at, up zero or parallel to the view
/// direction, angle outside (0, 180)); empty when it is one.
inline std::string camera_problem(const CameraValues& c) {
    double d[3], cr[3];
    for (int a = 0; a < 3; ++a) d[a] = c.at[a] - c.from[a];
    cr[0] = d[1] * c.up[2] - d[2] * c.up[1];
    cr[1] = d[2] * c.up[0] - d[0] * c.up[2];
    cr[2] = d[0] * c.up[1] - d[1] * c.up[0];
    const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double ul =
        std::sqrt(c.up[0] * c.up[0] + c.up[1] * c.up[1] + c.up[2] * c.up[2]);
    const double cl = std::sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
    if (!(dl > 0.0)) return "'from' and 'at' are the same point";
    if (!(cl > 1e-9 * dl * ul)) return "'up' is zero or parallel to the view direction";
    if (!(c.angle > 0.0 && c.angle < 180.0)) return "angle must be in (0, 180) degrees";
    return {};
}

/// The camera of ten values in the order above (from the text or field data).
inline CameraValues camera_from_values(const double v[10]) {
    CameraValues c;
    for (int a = 0; a < 3; ++a) {
        c.from[a] = v[a];
        c.at[a] = v[3 + a];
        c.up[a] = v[6 + a];
    }
    c.angle = v[9];
    return c;
}

/// Parses the ten comma-separated numbers into `out`; returns the problem
/// (a non-number, a count other than 10, camera_problem) or an empty string.
inline std::string parse_camera_text(const std::string& text, CameraValues& out) {
    std::vector<double> v;
    std::size_t begin = 0;
    while (begin <= text.size()) {
        std::size_t end = text.find(',', begin);
        if (end == std::string::npos) end = text.size();
        const std::string item = text.substr(begin, end - begin);
        char* stop = nullptr;
        const double x = std::strtod(item.c_str(), &stop);
        if (item.empty() || stop == item.c_str() || *stop != '\0' || !std::isfinite(x))
            return "'" + item + "' is not a finite number";
        v.push_back(x);
        begin = end + 1;
    }
    if (v.size() != 10)
        return "expected 10 comma-separated numbers (from x,y,z, at x,y,z, up x,y,z, "
               "angle in degrees), got " +
               std::to_string(v.size());
    const CameraValues c = camera_from_values(v.data());
    if (std::string p = camera_problem(c); !p.empty()) return p;
    out = c;
    return {};
}

}  // namespace radiosity
