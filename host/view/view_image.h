// view_image.h: what the preview shows, as 8-bit pixels ready for the swapchain. The final image
// is encoded exactly as write_png encodes it (src/io/png_io.cpp: exposure, clamp, sRGB), so the
// window shows the bytes `icvk render -o x.png` writes; the other modes are diagnostics.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "render/render_types.h"

namespace icvk::view {

enum class ViewMode { Final, Indirect, Coverage, Records, Error };
constexpr int k_view_mode_count = 5;
const char* view_mode_name(ViewMode m);

// The exact piecewise sRGB curve of `linear * scale`, clamped to [0, 1], rounded to a code; NaN and
// negatives give 0 (write_png's encoding).
uint8_t encode_srgb8(float linear, double scale);

struct DisplayImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> pixels;  // 4 bytes per pixel, RGBA, or BGRA when asked for
  std::string note;             // what the mode shows, or why it cannot (e.g. "coverage: ic only")
};

// `reference`: RGB of the same size for ViewMode::Error (empty: none loaded).
DisplayImage display_image(const RenderResult& r, ViewMode mode, float exposure, const std::vector<float>& reference,
                           bool bgra);

}  // namespace icvk::view
