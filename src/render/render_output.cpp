#include "render/render_output.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "shared/bvh_layout.h"
#include "shared/ray.h"

namespace icvk {
namespace {

void put3(std::vector<float>& image, size_t i, glm::vec3 v) {
  image[3 * i] = v.x;
  image[3 * i + 1] = v.y;
  image[3 * i + 2] = v.z;
}

}  // namespace

uint64_t rays_traced(const std::vector<glm::dvec4>& color_sums) {
  uint64_t rays = color_sums.size();
  for (const glm::dvec4& c : color_sums) rays += static_cast<uint64_t>(c.w);
  return rays;
}

void add_sums(std::vector<glm::dvec4>& sums, const std::vector<glm::vec4>& batch) {
  for (size_t i = 0; i < sums.size(); ++i) sums[i] += glm::dvec4(batch[i]);
}

void finish_images(const RenderAccumulators& acc, uint32_t width, uint32_t height, uint32_t samples, RenderResult& r) {
  const size_t n = size_t{width} * height;
  r.width = width;
  r.height = height;
  r.samples_done = samples;
  for (std::vector<float>* image : {&r.color, &r.direct, &r.indirect, &r.albedo, &r.normal}) image->assign(3 * n, 0.0f);
  r.depth.assign(n, std::numeric_limits<float>::infinity());
  r.material.assign(n, gpu::k_no_hit);
  const double scale = samples > 0 ? 1.0 / static_cast<double>(samples) : 0.0;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 color(glm::dvec3(acc.color[i]) * scale);
    const glm::vec3 direct(glm::dvec3(acc.direct[i]) * scale);
    put3(r.color, i, color);
    put3(r.direct, i, direct);
    put3(r.indirect, i, color - direct);
    if (std::bit_cast<uint32_t>(acc.normal_material[i].w) == gpu::k_no_hit) continue;
    r.material[i] = std::bit_cast<uint32_t>(acc.normal_material[i].w);
    put3(r.albedo, i, glm::vec3(acc.albedo_emission[i]));
    put3(r.normal, i, glm::vec3(acc.normal_material[i]));
    const float depth = acc.position_depth[i].w;
    if (depth < gpu::k_ray_far) r.depth[i] = depth;
  }
  r.volume.clear();
  if (acc.volume.size() == n) {
    r.volume.assign(3 * n, 0.0f);
    for (size_t i = 0; i < n; ++i) put3(r.volume, i, glm::vec3(glm::dvec3(acc.volume[i]) * scale));
  }
  r.rays = rays_traced(acc.color);
}

void add_batch_moments(RenderAccumulators& acc, const std::vector<glm::vec4>& color_batch,
                       const std::vector<glm::vec4>& direct_batch, uint32_t count) {
  const size_t n = color_batch.size();
  if (acc.color_sq.size() != n) acc.color_sq.assign(n, glm::dvec3(0.0));
  if (acc.indirect_sq.size() != n) acc.indirect_sq.assign(n, glm::dvec3(0.0));
  const double inv = 1.0 / static_cast<double>(count);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 c(color_batch[i]), ind = c - glm::dvec3(direct_batch[i]);
    acc.color_sq[i] += c * c * inv;  // n_j m_j^2 = S_j^2 / n_j
    acc.indirect_sq[i] += ind * ind * inv;
  }
  ++acc.submissions;
}

namespace {

// Variance of the mean of one value from its sum S over N samples and its sum of n_j m_j^2.
double variance_of_mean(double sum, double sum_sq, uint32_t samples, uint32_t batches) {
  const double n = static_cast<double>(samples);
  const double s2 = std::max(0.0, (sum_sq - sum * sum / n) / static_cast<double>(batches - 1));
  return s2 / n;
}

}  // namespace

void finish_variance(const RenderAccumulators& acc, uint32_t samples, RenderResult& r) {
  r.color_variance.clear();
  r.indirect_variance.clear();
  r.rel_std_error = image_rel_std_error(acc, samples);
  if (acc.submissions < 2 || samples == 0) return;
  const size_t n = acc.color_sq.size();
  r.color_variance.resize(3 * n);
  r.indirect_variance.resize(3 * n);
  for (size_t i = 0; i < n; ++i) {
    const glm::dvec3 c(acc.color[i]), ind = c - glm::dvec3(acc.direct[i]);
    for (int k = 0; k < 3; ++k) {
      r.color_variance[3 * i + k] = float(variance_of_mean(c[k], acc.color_sq[i][k], samples, acc.submissions));
      r.indirect_variance[3 * i + k] =
          float(variance_of_mean(ind[k], acc.indirect_sq[i][k], samples, acc.submissions));
    }
  }
}

double image_rel_std_error(const RenderAccumulators& acc, uint32_t samples) {
  if (acc.submissions < 2 || samples == 0 || acc.color_sq.size() != acc.color.size())
    return std::numeric_limits<double>::infinity();
  double var = 0, mean = 0;
  for (size_t i = 0; i < acc.color.size(); ++i) {
    const glm::dvec3 c(acc.color[i]);
    for (int k = 0; k < 3; ++k) {
      var += variance_of_mean(c[k], acc.color_sq[i][k], samples, acc.submissions);
      mean += c[k] / samples;
    }
  }
  if (!(mean > 0)) return 0.0;  // a black image is exact
  return std::sqrt(var / (3.0 * acc.color.size())) / (mean / (3.0 * acc.color.size()));
}

}  // namespace icvk
