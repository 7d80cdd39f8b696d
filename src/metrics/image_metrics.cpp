#include "metrics/image_metrics.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace icvk {

std::optional<Crop> parse_crop(const std::string& text) {
  std::array<uint32_t, 4> v{};
  const char* p = text.data();
  const char* end = text.data() + text.size();
  for (size_t i = 0; i < v.size(); ++i) {
    const auto [next, ec] = std::from_chars(p, end, v[i]);
    if (ec != std::errc() || next == p) return std::nullopt;
    p = next;
    if (i + 1 < v.size()) {
      if (p == end || *p != ',') return std::nullopt;
      ++p;
    }
  }
  if (p != end || v[2] == 0 || v[3] == 0) return std::nullopt;
  return Crop{v[0], v[1], v[2], v[3]};
}

namespace {

std::string shape(const ImageRef& im) {
  return std::to_string(im.width) + "x" + std::to_string(im.height) + "x" + std::to_string(im.channels);
}

void check_shape(const ImageRef& im, const char* what) {
  if (!im.data || im.channels == 0 || im.data->size() != size_t(im.width) * im.height * im.channels)
    throw std::invalid_argument(std::string(what) + ": data does not hold " + shape(im) + " values");
}

}  // namespace

ImageMetrics compare_images(const ImageRef& test, const ImageRef& ref, const std::vector<float>* ref_variance,
                            const MetricOptions& options) {
  check_shape(test, "test image");
  check_shape(ref, "reference image");
  if (test.width != ref.width || test.height != ref.height || test.channels != ref.channels)
    throw std::invalid_argument("images differ in size: " + shape(test) + " vs reference " + shape(ref));
  if (ref_variance && ref_variance->size() != ref.data->size())
    throw std::invalid_argument("the reference variance does not have the reference's shape " + shape(ref));
  const Crop c = options.crop.value_or(Crop{0, 0, ref.width, ref.height});
  if (c.width == 0 || c.height == 0 || uint64_t(c.x) + c.width > ref.width || uint64_t(c.y) + c.height > ref.height)
    throw std::invalid_argument("crop " + std::to_string(c.x) + "," + std::to_string(c.y) + "," +
                                std::to_string(c.width) + "," + std::to_string(c.height) + " is not inside the " +
                                std::to_string(ref.width) + "x" + std::to_string(ref.height) + " image");

  ImageMetrics m;
  m.has_variance = ref_variance != nullptr;
  double sum_a = 0, sum_r = 0, sum_d = 0, sum_d2 = 0, sum_rel = 0, sum_smape = 0, sum_var = 0;
  for (uint32_t y = c.y; y < c.y + c.height; ++y) {
    for (uint32_t x = c.x; x < c.x + c.width; ++x) {
      const size_t base = (size_t(y) * ref.width + x) * ref.channels;
      for (uint32_t ch = 0; ch < ref.channels; ++ch) {
        const double a = double((*test.data)[base + ch]), r = double((*ref.data)[base + ch]);
        if (!std::isfinite(a) || !std::isfinite(r)) {
          ++m.nonfinite;
          continue;
        }
        const double d = a - r;
        ++m.values;
        sum_a += a;
        sum_r += r;
        sum_d += d;
        sum_d2 += d * d;
        sum_rel += d * d / (r * r + options.rel_epsilon);
        const double denom = std::fabs(a) + std::fabs(r);
        if (denom > 0) sum_smape += 2.0 * std::fabs(d) / denom;
        m.max_error = std::max(m.max_error, std::fabs(d));
        if (ref_variance) {
          const double v = std::max(0.0, double((*ref_variance)[base + ch]));
          sum_var += v;
          if (std::fabs(d) > options.z * std::sqrt(v)) ++m.z_outliers;
        }
      }
    }
  }
  if (m.values == 0) return m;
  const double n = double(m.values);
  m.test_mean = sum_a / n;
  m.ref_mean = sum_r / n;
  m.mse = sum_d2 / n;
  m.rmse = std::sqrt(m.mse);
  m.rel_mse = sum_rel / n;
  m.smape = sum_smape / n;
  m.bias = sum_d / n;
  const double scale = std::fabs(m.ref_mean) > 0 ? std::fabs(m.ref_mean) : 0.0;
  m.nrmse = scale > 0 ? m.rmse / scale : 0.0;
  m.rel_bias = scale > 0 ? m.bias / scale : 0.0;
  if (ref_variance) {
    m.ref_variance_mean = sum_var / n;
    m.mse_corrected = std::max(0.0, m.mse - m.ref_variance_mean);
    m.nrmse_corrected = scale > 0 ? std::sqrt(m.mse_corrected) / scale : 0.0;
    m.z_fraction = double(m.z_outliers) / n;
  }
  return m;
}

namespace {
// The heatmap's colours are display (sRGB) values; write_png encodes linear values, so they are
// decoded here and come out of the PNG as designed.
float srgb_to_linear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }
}  // namespace

void heat_colour(double t, float rgb[3]) {
  // Piecewise-linear ramp: dark blue, blue, cyan, green, yellow, red, white.
  static constexpr float k_stops[7][3] = {{0.02f, 0.02f, 0.15f}, {0.1f, 0.2f, 0.8f}, {0.0f, 0.75f, 0.9f},
                                          {0.1f, 0.8f, 0.2f},    {0.95f, 0.9f, 0.1f}, {0.9f, 0.15f, 0.05f},
                                          {1.0f, 1.0f, 1.0f}};
  const double s = std::clamp(t, 0.0, 1.0) * 6.0;
  const int i = std::min(5, int(s));
  const float f = float(s - i);
  for (int c = 0; c < 3; ++c) rgb[c] = k_stops[i][c] + f * (k_stops[i + 1][c] - k_stops[i][c]);
}

std::vector<float> error_heatmap(const ImageRef& test, const ImageRef& ref, double max_relative, double eps) {
  check_shape(test, "test image");
  check_shape(ref, "reference image");
  if (test.width != ref.width || test.height != ref.height || test.channels != ref.channels)
    throw std::invalid_argument("images differ in size: " + shape(test) + " vs reference " + shape(ref));
  if (!(max_relative > 0)) throw std::invalid_argument("the heatmap's scale must be positive");
  const size_t pixels = size_t(ref.width) * ref.height;
  std::vector<float> out(pixels * 3);
  for (size_t i = 0; i < pixels; ++i) {
    double rel = 0;
    bool finite = true;
    for (uint32_t ch = 0; ch < ref.channels; ++ch) {
      const double a = double((*test.data)[i * ref.channels + ch]), r = double((*ref.data)[i * ref.channels + ch]);
      finite = finite && std::isfinite(a) && std::isfinite(r);
      rel += std::fabs(a - r) / (std::fabs(r) + eps);
    }
    float* rgb = &out[3 * i];
    if (!finite) {
      rgb[0] = 1.0f, rgb[1] = 0.0f, rgb[2] = 1.0f;
      continue;
    }
    heat_colour(rel / ref.channels / max_relative, rgb);
    for (int c = 0; c < 3; ++c) rgb[c] = srgb_to_linear(rgb[c]);
  }
  return out;
}

std::vector<float> block_means(const std::vector<float>& rgb, uint32_t width, uint32_t height, uint32_t block) {
  const uint32_t bw = block ? width / block : 0, bh = block ? height / block : 0;
  std::vector<float> out(size_t{3} * bw * bh, 0.0f);
  for (uint32_t by = 0; by < bh; ++by)
    for (uint32_t bx = 0; bx < bw; ++bx)
      for (int c = 0; c < 3; ++c) {
        double sum = 0.0;
        for (uint32_t y = by * block; y < (by + 1) * block; ++y)
          for (uint32_t x = bx * block; x < (bx + 1) * block; ++x) sum += double(rgb[3 * (size_t{y} * width + x) + size_t(c)]);
        out[3 * (size_t{by} * bw + bx) + size_t(c)] = static_cast<float>(sum / (double(block) * block));
      }
  return out;
}

}  // namespace icvk
