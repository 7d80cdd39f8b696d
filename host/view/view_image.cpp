#include "view/view_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace icvk::view {
namespace {

// write_png's encoding of an already scaled value: clamp, the exact piecewise sRGB curve (in
// double, so the rounding is the formula's), the nearest code. NaN and negatives give 0.
int srgb_code(double v) {
  if (!(v > 0.0)) v = 0.0;
  if (v > 1.0) v = 1.0;
  const double encoded = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return static_cast<int>(std::lround(encoded * 255.0));
}

// A heat ramp for t in [0, 1]: blue, cyan, green, yellow, red.
void heat(float t, uint8_t* rgb) {
  static const float k_stops[5][3] = {{0, 0, 1}, {0, 1, 1}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}};
  const float x = std::clamp(t, 0.0f, 1.0f) * 4.0f;
  const int i = std::min(3, static_cast<int>(x));
  const float f = x - static_cast<float>(i);
  for (int c = 0; c < 3; ++c)
    rgb[c] = static_cast<uint8_t>(std::lround(255.0f * (k_stops[i][c] * (1.0f - f) + k_stops[i + 1][c] * f)));
}

float luminance(const float* rgb) { return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]; }

// encode_srgb8 by table: the encoding rises monotonically with v, so a code is the number of the
// 255 values where it steps up that v has reached. Each step is found by bisection down to adjacent
// doubles, so the table gives encode_srgb8's code for every input, at an eighth of its cost (a
// pow per channel was 60 ms a frame at 512x512).
class SrgbSteps {
 public:
  SrgbSteps() {
    for (int k = 1; k < 256; ++k) {
      double lo = 0.0, hi = 1.0;  // code(lo) < k <= code(hi)
      for (;;) {
        const double mid = lo + 0.5 * (hi - lo);
        if (mid <= lo || mid >= hi) break;
        (srgb_code(mid) >= k ? hi : lo) = mid;
      }
      first_[static_cast<size_t>(k - 1)] = hi;
    }
  }
  uint8_t code(double v) const {
    if (!(v > 0.0)) return 0;  // also NaN
    return static_cast<uint8_t>(std::upper_bound(first_.begin(), first_.end(), v) - first_.begin());
  }

 private:
  std::array<double, 255> first_{};  // first_[k - 1]: the least v whose code is k or more
};

void tone_map(const std::vector<float>& rgb, float exposure, std::vector<uint8_t>& out) {
  static const SrgbSteps steps;
  const double scale = std::exp2(static_cast<double>(exposure));
  for (size_t i = 0; i < rgb.size() / 3; ++i) {
    for (int c = 0; c < 3; ++c)
      out[4 * i + static_cast<size_t>(c)] = steps.code(static_cast<double>(rgb[3 * i + static_cast<size_t>(c)]) * scale);
    out[4 * i + 3] = 255;
  }
}

}  // namespace

const char* view_mode_name(ViewMode m) {
  switch (m) {
    case ViewMode::Final: return "final image";
    case ViewMode::Indirect: return "indirect only";
    case ViewMode::Coverage: return "record-weight coverage";
    case ViewMode::Records: return "record centres and footprints";
    case ViewMode::Error: return "error against the reference";
  }
  return "?";
}

uint8_t encode_srgb8(float linear, double scale) {
  return static_cast<uint8_t>(srgb_code(static_cast<double>(linear) * scale));
}

DisplayImage display_image(const RenderResult& r, ViewMode mode, float exposure, const std::vector<float>& reference,
                           bool bgra) {
  DisplayImage d;
  d.width = r.width;
  d.height = r.height;
  const size_t pixels = size_t{r.width} * r.height;
  d.pixels.assign(4 * pixels, 0);
  if (r.color.size() != 3 * pixels) return d;
  const bool ic = !r.ic_coverage.empty();
  if ((mode == ViewMode::Coverage || mode == ViewMode::Records) && !ic) {
    d.note = std::string(view_mode_name(mode)) + ": method ic only; showing the final image";
    mode = ViewMode::Final;
  }
  if (mode == ViewMode::Error && reference.size() != r.color.size()) {
    // A resized window (or a docked panel) renders another size than the reference's.
    d.note = reference.empty() ? "error: no reference loaded (--reference FILE.exr); showing the final image"
                               : "error: the reference is not the image's size (" + std::to_string(r.width) + "x" +
                                     std::to_string(r.height) + "); showing the final image";
    mode = ViewMode::Final;
  }
  switch (mode) {
    case ViewMode::Final: tone_map(r.color, exposure, d.pixels); break;
    case ViewMode::Indirect: tone_map(r.indirect, exposure, d.pixels); break;
    case ViewMode::Records: tone_map(r.ic_overlay, exposure, d.pixels); break;
    case ViewMode::Coverage: {
      // Weight sums 0..4 on the ramp; surface pixels no record reaches (the fallback) in magenta.
      for (size_t i = 0; i < pixels; ++i) {
        uint8_t* p = &d.pixels[4 * i];
        p[3] = 255;
        if (!std::isfinite(r.depth[i])) continue;
        const float w = r.ic_coverage[i];
        if (!(w > 0.0f)) {
          p[0] = 255, p[1] = 0, p[2] = 255;
        } else {
          heat(w / 4.0f, p);
        }
      }
      d.note = "coverage: weight sum 0 (blue) to 4 (red); magenta: no record reaches (fallback)";
      break;
    }
    case ViewMode::Error: {
      // Relative error of the luminance, 0 (blue) to 50 % (red), with 0.01 added below so that
      // black pixels do not divide by zero.
      double sum = 0.0;
      for (size_t i = 0; i < pixels; ++i) {
        const float l = luminance(&r.color[3 * i]), lr = luminance(&reference[3 * i]);
        const float e = std::fabs(l - lr) / (std::fabs(lr) + 0.01f);
        sum += static_cast<double>(e);
        heat(2.0f * e, &d.pixels[4 * i]);
        d.pixels[4 * i + 3] = 255;
      }
      char text[128];
      std::snprintf(text, sizeof text, "error: |L - L_ref| / (L_ref + 0.01), 0 (blue) to 50 %% (red); mean %.2f %%",
                    100.0 * sum / static_cast<double>(pixels));
      d.note = text;
      break;
    }
  }
  if (bgra)
    for (size_t i = 0; i < pixels; ++i) std::swap(d.pixels[4 * i], d.pixels[4 * i + 2]);
  return d;
}

}  // namespace icvk::view
