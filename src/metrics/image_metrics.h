// image_metrics.h: how far an image is from a reference. One implementation serves `icvk diff`,
// `icvk study` and the tests, so a figure in a report means the same thing everywhere.
//
// Every metric is over the values (pixels x channels) of the region compared:
//   MSE       mean (a - r)^2                     RMSE = sqrt(MSE)
//   relMSE    mean (a - r)^2 / (r^2 + eps)       (Rousselle et al. 2011; eps stated, default 1e-2)
//   nRMSE     RMSE / mean(r)                     ("relative RMSE": the figure the docs quote)
//   SMAPE     mean 2|a - r| / (|a| + |r|)        (0 where both are 0)
//   bias      mean (a - r)                       relative bias = bias / mean(r)
//   max       max |a - r|
// With the reference's per-value variance (of its mean), also:
//   MSE_corr  MSE - mean var_r: the expected MSE against the exact image, since a noisy reference
//             adds its own variance to every squared difference (clamped at 0); nRMSE_corr likewise
//   z count   values with |a - r| > z * sqrt(var_r): differences the reference's noise cannot
//             explain (z = 3 by default; a path-traced test image fails them by its own noise too)
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace icvk {

// A window of the image: x, y of the top-left pixel, width and height.
struct Crop {
  uint32_t x = 0, y = 0, width = 0, height = 0;
};

// Parses "X,Y,W,H"; nullopt if malformed.
std::optional<Crop> parse_crop(const std::string& text);

// Row-major pixels from the top-left, `channels` floats each.
struct ImageRef {
  const std::vector<float>* data = nullptr;
  uint32_t width = 0, height = 0, channels = 3;
};

struct MetricOptions {
  double rel_epsilon = 1e-2;  // relMSE's eps
  double z = 3.0;             // the z-test's threshold in standard errors
  std::optional<Crop> crop;   // whole image when absent
};

struct ImageMetrics {
  uint64_t values = 0;     // compared (pixels x channels)
  uint64_t nonfinite = 0;  // values where a or r is NaN or infinite (left out of every sum)
  double ref_mean = 0.0, test_mean = 0.0;
  double mse = 0.0, rmse = 0.0, rel_mse = 0.0, nrmse = 0.0, smape = 0.0;
  double bias = 0.0, rel_bias = 0.0, max_error = 0.0;
  bool has_variance = false;
  double ref_variance_mean = 0.0;  // mean var_r
  double mse_corrected = 0.0, nrmse_corrected = 0.0;
  uint64_t z_outliers = 0;
  double z_fraction = 0.0;
};

// Compares `test` with `ref` (same size and channels, else std::invalid_argument naming both
// sizes); `ref_variance`, if given, has the same shape. A crop outside the image is an error.
ImageMetrics compare_images(const ImageRef& test, const ImageRef& ref, const std::vector<float>* ref_variance,
                            const MetricOptions& options = {});

// The means of `block` x `block` pixels of an RGB image (the partial blocks at the right and
// bottom edges left out): (width / block) x (height / block) pixels.
std::vector<float> block_means(const std::vector<float>& rgb, uint32_t width, uint32_t height, uint32_t block);

// A false-colour image (RGB) of the per-pixel relative error |a - r| / (|r| + eps), averaged over
// the channels, mapped from 0 (dark blue) through green and yellow to `max_relative` and above
// (white); NaN or infinite pixels are magenta. The values are linear, ready for write_png.
std::vector<float> error_heatmap(const ImageRef& test, const ImageRef& ref, double max_relative, double eps = 1e-2);

// The colour the heatmap gives a relative error t in [0, 1] of its scale (outside: clamped).
void heat_colour(double t, float rgb[3]);

}  // namespace icvk
