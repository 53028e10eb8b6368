#pragma once
// The one exposure rule of the project's pictures: `radiosity solve --image`
// and the first frame of `radiosity-view` both use it. Depends on nothing.

#include <algorithm>
#include <utility>
#include <vector>

namespace radiosity {

/// Rec. 709 luminance of linear RGB.
inline double luminance(double r, double g, double b) {
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

/// The exposure that maps the area-weighted 95th percentile of the given
/// (luminance, area) pairs to 0.9: pass the leaves that do not emit (all
/// leaves when every one emits). 1 when the list is empty or that percentile
/// is black. Non-finite luminances must be left out by the caller.
inline double auto_exposure(std::vector<std::pair<double, double>> luminance_area) {
    std::sort(luminance_area.begin(), luminance_area.end());
    double total = 0.0;
    for (const auto& la : luminance_area) total += la.second;
    double acc = 0.0;
    double l95 = luminance_area.empty() ? 0.0 : luminance_area.back().first;
    for (const auto& la : luminance_area) {
        acc += la.second;
        if (acc >= 0.95 * total) {
            l95 = la.first;
            break;
        }
    }
    return l95 > 0.0 ? 0.9 / l95 : 1.0;
}

}  // namespace radiosity
