#pragma once
// Tone mapping of linear radiosity values to display bytes, on the CPU.

#include <array>

#include <vtkDataArray.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>

#include "radiosity/exposure.h"

namespace lcts::view {

/// Display transform: byte = 255 · clamp((exposure · value)^(1/gamma), 0, 1).
struct ToneMap {
    double exposure = 1.0;  ///< linear scale, > 0
    double gamma = 2.2;     ///< display gamma, > 0
};

/// Rec. 709 luminance of a linear RGB triple.
inline double luminance(const double rgb[3]) {
    return radiosity::luminance(rgb[0], rgb[1], rgb[2]);
}

/// One RGB triple through `map`, rounded; negative values count as 0 and a
/// non-finite component turns the whole triple magenta so that it shows.
std::array<unsigned char, 3> tone_map(const double rgb[3], const ToneMap& map);

/// Every tuple of the 3-component `rgb` through `map`, as a new array named
/// "display_rgb".
vtkSmartPointer<vtkUnsignedCharArray> tone_map_array(vtkDataArray* rgb,
                                                     const ToneMap& map);

/// The exposure of radiosity/exposure.h (the one `radiosity solve --image`
/// uses) for the solution's cell-data `radiosity`: non-emitting cells (whose
/// `emission` is zero; all cells when there is no `emission` array or every
/// cell emits) weighted by area.
double auto_exposure(vtkPolyData* solution);

/// Per-tuple luminance of a 3-component array, as a new array named "luminance".
vtkSmartPointer<vtkDataArray> luminance_array(vtkDataArray* rgb);

}  // namespace lcts::view
