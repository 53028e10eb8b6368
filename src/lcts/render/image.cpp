#include "lcts/render/image.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "lcts/util/output_files.h"

// stb's writer is compiled here with internal linkage, so another translation
// unit of the program may include its own copy without clashing.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb/stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace lcts {

unsigned char to_srgb8(float linear) {
    if (!(linear > 0.0f)) return 0;
    if (linear >= 1.0f) return 255;
    const float s = linear <= 0.0031308f
                        ? 12.92f * linear
                        : 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
    return static_cast<unsigned char>(std::lround(s * 255.0f));
}

std::vector<unsigned char> to_srgb8(const Image& image) {
    std::vector<unsigned char> bytes;
    bytes.reserve(image.pixels.size() * 3);
    for (const Vec3& p : image.pixels)
        for (int c = 0; c < 3; ++c) bytes.push_back(to_srgb8(p[c]));
    return bytes;
}

std::string encode_png(const Image& image) {
    if (image.width <= 0 || image.height <= 0)
        throw std::runtime_error("write_png: empty image");
    const std::vector<unsigned char> pixels = to_srgb8(image);
    std::string out;
    auto append = [](void* context, void* data, int size) {
        static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                                   static_cast<std::size_t>(size));
    };
    if (!stbi_write_png_to_func(append, &out, image.width, image.height, 3, pixels.data(),
                                image.width * 3))
        throw std::runtime_error("cannot encode a PNG image");
    return out;
}

void write_png(const std::filesystem::path& path, const Image& image) {
    write_file_atomically(path, encode_png(image));
}

}  // namespace lcts
