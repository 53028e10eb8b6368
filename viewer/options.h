#pragma once
// The memory a screenshot of radiosity-view needs, checked against a budget
// (lcts/util/memory.h) before anything starts. Plain C++ without VTK.

#include <cstdint>

namespace lcts::view {

/// Estimated peak memory of an offscreen screenshot of width × height pixels
/// rendered with `samples` multisamples: the multisampled colour and depth
/// buffers, the resolved buffers, the grabbed RGB image and the PNG
/// encoding (per pixel 8·samples + 8 + 3·3 bytes).
std::uint64_t screenshot_bytes(int width, int height, int samples);

}  // namespace lcts::view
