#pragma once
// Linear images as OpenEXR files, for renderers' conventions (pbrt, Mitsuba):
// the values as they are, no exposure, no curve.

#include <string>

#include "lcts/render/image.h"

namespace radiosity {

/// The bytes of an OpenEXR file of `image`: channels R, G, B as 32-bit floats,
/// ZIP-compressed scan lines, row 0 at the top, the values unchanged
/// (non-finite ones too). Throws std::runtime_error for an empty image or
/// when OpenEXR fails.
std::string encode_exr(const lcts::Image& image);

}  // namespace radiosity
