#pragma once
// Statistics of rendered images for tests: means with standard errors.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace icvk::test {

struct MeanAndError {
  double mean = 0.0;
  double error = 0.0;  // standard error of the mean
};

// Mean of channel c of an RGB image over its pixels, each taken as an independent sample.
inline MeanAndError channel_mean(const std::vector<float>& rgb, int c) {
  const size_t n = rgb.size() / 3;
  double sum = 0.0, sum2 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double v = rgb[3 * i + size_t(c)];
    sum += v;
    sum2 += v * v;
  }
  MeanAndError m;
  m.mean = sum / double(n);
  const double var = std::max(0.0, sum2 / double(n) - m.mean * m.mean) * double(n) / double(n - 1);
  m.error = std::sqrt(var / double(n));
  return m;
}

struct PatchStats {
  double mean[3] = {0, 0, 0};
  double error[3] = {0, 0, 0};
};

// Square patches of side `patch` over a size x size image, row-major. Each pixel's estimate is
// the average of two independent renders a and b; the noise of that average is estimated from
// their difference (Var((a + b) / 2) = E[(a - b)^2] / 4 for independent a, b of equal variance).
inline std::vector<PatchStats> patch_means_from_pair(const std::vector<float>& a, const std::vector<float>& b,
                                                     uint32_t size, uint32_t patch) {
  const uint32_t per_side = size / patch;
  std::vector<PatchStats> out(size_t{per_side} * per_side);
  const double count = double(patch) * patch;
  for (uint32_t py = 0; py < per_side; ++py) {
    for (uint32_t px = 0; px < per_side; ++px) {
      PatchStats& s = out[size_t{py} * per_side + px];
      for (int c = 0; c < 3; ++c) {
        double sum = 0.0, diff2 = 0.0;
        for (uint32_t y = py * patch; y < (py + 1) * patch; ++y) {
          for (uint32_t x = px * patch; x < (px + 1) * patch; ++x) {
            const size_t i = 3 * (size_t{y} * size + x) + size_t(c);
            sum += 0.5 * (double(a[i]) + double(b[i]));
            diff2 += (double(a[i]) - double(b[i])) * (double(a[i]) - double(b[i]));
          }
        }
        s.mean[c] = sum / count;
        s.error[c] = std::sqrt(diff2 / 4.0) / count;
      }
    }
  }
  return out;
}

}  // namespace icvk::test
