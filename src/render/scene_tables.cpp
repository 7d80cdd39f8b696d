#include "render/scene_tables.h"

#include <bit>
#include <cmath>
#include <stdexcept>

#include "accel/aabb.h"
#include "shared/bvh_layout.h"
#include "shared/lights.h"
#include "shared/features.h"

namespace icvk {
namespace {

glm::uvec4 float_texel(glm::vec3 v) {
  return {std::bit_cast<uint32_t>(v.x), std::bit_cast<uint32_t>(v.y), std::bit_cast<uint32_t>(v.z), 0u};
}

}  // namespace

void build_alias_table(const std::vector<double>& weights, std::vector<gpu::GpuLight>& lights) {
  const size_t n = weights.size();
  double sum = 0.0;
  for (double w : weights) sum += w;
  if (n == 0 || !(sum > 0.0)) throw std::invalid_argument("alias table: weights must have a positive sum");
  // Vose, "A linear algorithm for generating random numbers with a given distribution", 1991.
  std::vector<double> scaled(n);
  std::vector<size_t> small, large;
  for (size_t i = 0; i < n; ++i) {
    scaled[i] = weights[i] * static_cast<double>(n) / sum;
    (scaled[i] < 1.0 ? small : large).push_back(i);
  }
  while (!small.empty() && !large.empty()) {
    size_t s = small.back(), l = large.back();
    small.pop_back();
    lights[s].alias_prob = static_cast<float>(scaled[s]);
    lights[s].alias_index = static_cast<uint32_t>(l);
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  for (size_t i : large) lights[i].alias_prob = 1.0f, lights[i].alias_index = static_cast<uint32_t>(i);
  for (size_t i : small) lights[i].alias_prob = 1.0f, lights[i].alias_index = static_cast<uint32_t>(i);
  for (size_t i = 0; i < n; ++i) lights[i].select_pdf = static_cast<float>(weights[i] / sum);
}

SceneTables build_scene_tables(const Scene& scene) {
  SceneTables t;
  t.features = scene_features(scene);
  t.bvh = build_gpu_bvh(scene.positions, scene.material_ids);

  for (const Material& m : scene.materials) {
    gpu::GpuMaterial g{};
    g.albedo = m.albedo;
    g.emission = m.emission;
    t.materials.push_back(g);
  }

  // Lights in BVH leaf order; each triangle's select pdf goes into its texel 2.w (read on hits).
  const uint32_t triangles = static_cast<uint32_t>(t.bvh.triangles.size() / gpu::k_bvh_triangle_texels);
  std::vector<double> power;
  std::vector<uint32_t> light_triangle;
  for (uint32_t i = 0; i < triangles; ++i) {
    uint32_t material = t.bvh.triangles[3 * size_t{i} + 1].w;
    glm::vec3 e = scene.materials[material].emission;
    if (!(gpu::luminance(e) > 0.0f)) continue;
    glm::vec3 v0 = gpu::triangle_vertex(t.bvh.triangles[3 * size_t{i}]);
    glm::vec3 e1 = gpu::triangle_vertex(t.bvh.triangles[3 * size_t{i} + 1]) - v0;
    glm::vec3 e2 = gpu::triangle_vertex(t.bvh.triangles[3 * size_t{i} + 2]) - v0;
    float area = 0.5f * glm::length(glm::cross(e1, e2));
    gpu::GpuLight l{};
    l.v0 = v0;
    l.edge1 = e1;
    l.edge2 = e2;
    l.emission = e;
    l.area = area;
    t.lights.push_back(l);
    power.push_back(static_cast<double>(gpu::k_pi * area * gpu::luminance(e)));
    light_triangle.push_back(i);
  }
  if (!t.lights.empty()) {
    build_alias_table(power, t.lights);
    for (size_t k = 0; k < t.lights.size(); ++k) {
      t.bvh.triangles[3 * size_t{light_triangle[k]} + 2].w = std::bit_cast<uint32_t>(t.lights[k].select_pdf);
      t.total_light_power += static_cast<float>(power[k]);
    }
  } else {
    t.lights.push_back(gpu::GpuLight{});  // never read: the kernels are specialized without lights
  }

  if (!scene.normals.empty()) {
    t.shading_normals.reserve(3 * size_t{triangles});
    for (uint32_t i = 0; i < triangles; ++i) {
      uint32_t original = t.bvh.triangles[3 * size_t{i}].w;
      for (uint32_t v = 0; v < 3; ++v) t.shading_normals.push_back(float_texel(scene.normals[3 * size_t{original} + v]));
    }
  } else {
    t.shading_normals.push_back(glm::uvec4(0u));
  }

  t.feature_mask = (t.features.has_sky ? gpu::k_feature_sky : 0u) |
                   (t.lights.size() > 0 && t.features.has_emissive_triangles ? gpu::k_feature_lights : 0u) |
                   (scene.normals.empty() ? 0u : gpu::k_feature_normals);
  Aabb bounds;
  for (const glm::vec3& p : scene.positions) bounds.grow(p);
  t.scene_radius = 0.5f * glm::length(bounds.extent());
  return t;
}

}  // namespace icvk
