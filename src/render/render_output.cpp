#include "render/render_output.h"

#include <bit>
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
  const double scale = samples > 0 ? 1.0 / static_cast<double>(samples) : 0.0;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 color(glm::dvec3(acc.color[i]) * scale);
    const glm::vec3 direct(glm::dvec3(acc.direct[i]) * scale);
    put3(r.color, i, color);
    put3(r.direct, i, direct);
    put3(r.indirect, i, color - direct);
    if (std::bit_cast<uint32_t>(acc.normal_material[i].w) == gpu::k_no_hit) continue;
    put3(r.albedo, i, glm::vec3(acc.albedo_emission[i]));
    put3(r.normal, i, glm::vec3(acc.normal_material[i]));
    const float depth = acc.position_depth[i].w;
    if (depth < gpu::k_ray_far) r.depth[i] = depth;
  }
  r.rays = rays_traced(acc.color);
}

}  // namespace icvk
