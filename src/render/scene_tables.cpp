#include "render/scene_tables.h"

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "accel/aabb.h"
#include "render/media_tables.h"
#include "shared/bvh_layout.h"
#include "shared/lights.h"
#include "shared/features.h"

namespace icvk {
namespace {

glm::uvec4 float_texel(glm::vec3 v) {
  return {std::bit_cast<uint32_t>(v.x), std::bit_cast<uint32_t>(v.y), std::bit_cast<uint32_t>(v.z), 0u};
}

// Float spacing grows with distance from 0: near 1e5 it is 1/128, and the ray offsets, which are
// a few hundred spacings (shared/ray.h), then cross a room two units wide. So an axis on which
// the whole scene lies farther from 0 than its own extent is translated toward 0. The translation
// is a multiple of the spacing at the scene's nearest coordinate on that axis, so every moved
// coordinate is exact: the geometry moves as a whole and keeps its shape.
glm::dvec3 table_origin(const Aabb& b) {
  glm::dvec3 origin(0.0);
  if (b.empty()) return origin;
  for (int k = 0; k < 3; ++k) {
    const float lo = b.lo[k], hi = b.hi[k];
    const float nearest = lo > 0.0f ? lo : (hi < 0.0f ? -hi : 0.0f);  // 0: the range holds 0
    if (!(double(nearest) > double(hi) - double(lo))) continue;
    const double spacing = double(std::nextafter(nearest, std::numeric_limits<float>::infinity())) - double(nearest);
    origin[k] = std::round(0.5 * (double(lo) + double(hi)) / spacing) * spacing;
  }
  return origin;
}

}  // namespace

void build_alias_table(const std::vector<double>& weights, std::vector<gpu::GpuLight>& lights) {
  const size_t n = weights.size();
  double sum = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0) || !std::isfinite(w)) throw std::invalid_argument("alias table: weights must be finite and >= 0");
    sum += w;
  }
  if (n == 0 || !(sum > 0.0) || !std::isfinite(sum) || n > 0xFFFFFFFFull) {
    throw std::invalid_argument("alias table: weights must have a positive, finite sum");
  }
  // Vose, "A linear algorithm for generating random numbers with a given distribution", 1991.
  std::vector<double> scaled(n), keep(n, 1.0);
  std::vector<uint32_t> alias(n);
  std::vector<size_t> small, large;
  for (size_t i = 0; i < n; ++i) {
    scaled[i] = weights[i] * static_cast<double>(n) / sum;
    alias[i] = static_cast<uint32_t>(i);
    (scaled[i] < 1.0 ? small : large).push_back(i);
  }
  while (!small.empty() && !large.empty()) {
    const size_t s = small.back(), l = large.back();
    small.pop_back();
    keep[s] = scaled[s];
    alias[s] = static_cast<uint32_t>(l);
    scaled[l] -= 1.0 - scaled[s];
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left keeps its slot (rounding leftovers on either list).

  // The kernels draw slot floor(u * n / 2^32) and keep it when a 32-bit coin is below the
  // threshold (shaders/shared/shading.h choose_light): the probabilities they realize differ from
  // the ideal ones by up to n / 2^32 and 2^-32 per slot. select_pdf is the realized probability,
  // computed exactly here, so next-event estimation stays unbiased.
  constexpr double k_two32 = 4294967296.0;
  std::vector<double> pick(n, 0.0);
  for (size_t s = 0; s < n; ++s) {
    // The words u with floor(u * n / 2^32) = s: ceil(s * 2^32 / n) <= u < ceil((s + 1) * 2^32 / n).
    const auto first_word = [n](size_t slot) {
      const uint64_t x = static_cast<uint64_t>(slot) << 32;  // slot <= n < 2^32: no overflow
      return (x + n - 1) / n;
    };
    const double slot_p = static_cast<double>(first_word(s + 1) - first_word(s)) / k_two32;
    uint64_t threshold = static_cast<uint64_t>(std::llround(keep[s] * k_two32));
    if (threshold >= (uint64_t{1} << 32) || alias[s] == s) {
      alias[s] = static_cast<uint32_t>(s);  // keeps the slot whatever the coin says
      threshold = 0xFFFFFFFFull;
    }
    lights[s].alias_threshold = static_cast<uint32_t>(threshold);
    lights[s].alias_index = alias[s];
    const double kept = alias[s] == s ? 1.0 : static_cast<double>(threshold) / k_two32;
    pick[s] += slot_p * kept;
    pick[alias[s]] += slot_p * (1.0 - kept);
  }
  for (size_t i = 0; i < n; ++i) lights[i].select_pdf = static_cast<float>(pick[i]);
}

glm::dvec3 scene_table_origin(const Scene& scene) {
  Aabb bounds;
  for (const glm::vec3& p : scene.positions) bounds.grow(p);
  return table_origin(bounds);
}

SceneTables build_scene_tables(const Scene& scene) {
  SceneTables t;
  t.features = scene_features(scene);
  Aabb bounds;
  for (const glm::vec3& p : scene.positions) bounds.grow(p);
  t.origin = table_origin(bounds);
  if (t.origin == glm::dvec3(0.0)) {
    t.bvh = build_gpu_bvh(scene.positions, scene.material_ids);
  } else {
    std::vector<glm::vec3> moved(scene.positions.size());
    for (size_t i = 0; i < moved.size(); ++i) moved[i] = glm::vec3(glm::dvec3(scene.positions[i]) - t.origin);
    t.bvh = build_gpu_bvh(moved, scene.material_ids);
  }

  for (const Material& m : scene.materials) {
    gpu::GpuMaterial g{};
    g.albedo = m.albedo;
    g.emission = m.emission;
    g.flags = static_cast<uint32_t>(effective_type(m));
    g.roughness = m.roughness;
    g.metallic = m.metallic;
    g.specular_weight = m.specular_weight;
    g.exponent = m.exponent;
    // Plastic's dielectric F0: 0.04 (an index of refraction of 1.5) times the specular colour,
    // at most 1 (KHR_materials_specular).
    g.specular = m.type == MaterialType::plastic ? glm::min(0.04f * m.specular, glm::vec3(1.0f)) : m.specular;
    t.materials.push_back(g);
  }

  const bool textures = t.features.has_textures;
  bool unlisted_emitters = false;
  // Lights in BVH leaf order; each triangle's select pdf goes into its texel 2.w (read on hits).
  const uint32_t triangles = static_cast<uint32_t>(t.bvh.triangles.size() / gpu::k_bvh_triangle_texels);
  std::vector<double> power;
  std::vector<uint32_t> light_triangle;
  for (uint32_t i = 0; i < triangles; ++i) {
    uint32_t material = t.bvh.triangles[3 * size_t{i} + 1].w;
    glm::vec3 e = scene.materials[material].emission;
    if (!(gpu::luminance(e) > 0.0f)) continue;
    // An emissive texture varies over the triangle: next-event estimation, which knows each light
    // by one emission, leaves it out (select_pdf 0), and paths find its light where they hit it.
    if (textures && scene.materials[material].emissive_texture.used()) {
      unlisted_emitters = true;
      continue;
    }
    glm::vec3 v0 = gpu::triangle_vertex(t.bvh.triangles[3 * size_t{i}]);
    glm::vec3 e1 = gpu::triangle_vertex(t.bvh.triangles[3 * size_t{i} + 1]) - v0;
    glm::vec3 e2 = gpu::triangle_vertex(t.bvh.triangles[3 * size_t{i} + 2]) - v0;
    const float area = 0.5f * glm::length(glm::cross(e1, e2));
    gpu::GpuLight l{};
    l.v0 = v0;
    l.edge1 = e1;
    l.edge2 = e2;
    l.emission = e;
    l.area = area;
    t.lights.push_back(l);
    power.push_back(static_cast<double>(gpu::k_pi) * static_cast<double>(area) * static_cast<double>(gpu::luminance(e)));
    light_triangle.push_back(i);
  }
  if (!light_triangle.empty()) {
    build_alias_table(power, t.lights);
    double total = 0.0;
    for (size_t k = 0; k < t.lights.size(); ++k) {
      t.bvh.triangles[3 * size_t{light_triangle[k]} + 2].w = std::bit_cast<uint32_t>(t.lights[k].select_pdf);
      total += power[k];
    }
    t.total_light_power = static_cast<float>(total);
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
  if (textures) {
    std::vector<uint32_t> leaf_original(triangles);
    for (uint32_t i = 0; i < triangles; ++i) leaf_original[i] = t.bvh.triangles[3 * size_t{i}].w;
    t.surface_base = append_texture_tables(scene, leaf_original, t.shading_normals, t.materials, t.textures);
  }

  // Media that scatter or absorb, in table space (shared/media.h); one dummy entry without.
  append_media_tables(scene, t.origin, t.media, t.media_data);
  if (t.media.empty()) t.media.push_back(gpu::GpuMedium{});  // never read: no kernel is built with media
  if (t.media_data.empty()) t.media_data.push_back(0.0f);

  t.feature_mask = (t.features.has_sky ? gpu::k_feature_sky : 0u) |
                   (t.features.has_media() ? gpu::k_feature_media : 0u) |
                   (t.features.media_grid_count > 0 ? gpu::k_feature_media_grid : 0u) |
                   (light_triangle.empty() && !unlisted_emitters ? 0u : gpu::k_feature_lights) |
                   (scene.normals.empty() ? 0u : gpu::k_feature_normals) |
                   (t.features.has_lobe[uint32_t(MaterialType::conductor)] ? gpu::k_feature_conductor : 0u) |
                   (t.features.has_lobe[uint32_t(MaterialType::plastic)] ? gpu::k_feature_plastic : 0u) |
                   (t.features.has_lobe[uint32_t(MaterialType::phong)] ? gpu::k_feature_phong : 0u) |
                   (textures ? gpu::k_feature_textures : 0u) |
                   (t.features.has_normal_maps ? gpu::k_feature_normal_maps : 0u);
  t.scene_radius = 0.5f * glm::length(bounds.extent());
  return t;
}

}  // namespace icvk
