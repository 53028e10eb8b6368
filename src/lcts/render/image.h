#pragma once
// A linear-RGB float image and its PNG writer (8-bit sRGB, via stb_image_write).

#include <filesystem>
#include <string>
#include <vector>

#include "lcts/geometry/vec.h"

namespace lcts {

/// Row-major RGB image, row 0 at the top; values are linear radiance-like
/// colours, nominally in [0, 1] (clamped when written).
struct Image {
    int width = 0;
    int height = 0;
    std::vector<Vec3> pixels;  ///< width·height entries

    Image() = default;
    /// A width×height image filled with `fill`; sizes must be >= 0.
    Image(int w, int h, const Vec3& fill = Vec3::Zero())
        : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, fill) {}
    Vec3& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
    const Vec3& at(int x, int y) const {
        return pixels[static_cast<std::size_t>(y) * width + x];
    }
};

/// 8-bit sRGB encoding of a linear value in [0, 1] (clamped; NaN gives 0).
unsigned char to_srgb8(float linear);

/// The image as interleaved 8-bit sRGB bytes (3 per pixel, row 0 first).
std::vector<unsigned char> to_srgb8(const Image& image);

/// The bytes of `image` as an 8-bit RGB PNG file. Throws std::runtime_error for
/// an empty image.
std::string encode_png(const Image& image);

/// Writes `image` as a PNG to `path` through a checked, synced temporary and a
/// rename (lcts::write_file_atomically). Throws std::runtime_error when the
/// image is empty or the file cannot be written.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace lcts
