// screenshot.h: writes the window's 8-bit pixels as a PNG (the swapchain image read back; no tone
// mapping, it is already in the image).
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

namespace icvk::view {

// `rgb`: width*height*3 bytes, row-major from the top-left. Atomic; throws IoError.
void write_png8(const std::filesystem::path& path, uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb);

}  // namespace icvk::view
