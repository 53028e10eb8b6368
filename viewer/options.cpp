#include "viewer/options.h"

namespace lcts::view {

std::uint64_t screenshot_bytes(int width, int height, int samples) {
    const std::uint64_t pixels =
        static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
    const std::uint64_t per_pixel =
        8u * static_cast<std::uint64_t>(samples > 1 ? samples : 1) + 8u + 9u;
    return pixels * per_pixel;
}

}  // namespace lcts::view
