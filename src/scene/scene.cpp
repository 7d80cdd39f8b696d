#include "scene/scene.h"

#include "util/hash.h"

namespace icvk {
namespace {

bool any_positive(const glm::vec3& v) { return v.x > 0.0f || v.y > 0.0f || v.z > 0.0f; }

}  // namespace

uint64_t scene_content_hash(const Scene& scene) {
  uint64_t h = fnv1a("icvk scene", 10);
  h = hash_u32(static_cast<uint32_t>(scene.positions.size()), h);
  for (const glm::vec3& p : scene.positions) h = hash_vec3(p, h);
  h = hash_u32(static_cast<uint32_t>(scene.normals.size()), h);
  for (const glm::vec3& n : scene.normals) h = hash_vec3(n, h);
  h = hash_u32(static_cast<uint32_t>(scene.material_ids.size()), h);
  for (uint32_t m : scene.material_ids) h = hash_u32(m, h);
  h = hash_u32(static_cast<uint32_t>(scene.materials.size()), h);
  for (const Material& m : scene.materials) {
    h = hash_vec3(m.emission, hash_vec3(m.albedo, h));
    // Only glossy materials hash their lobe, so a diffuse scene keeps the hash (and its cache
    // files) it had before glossy materials existed.
    if (!m.glossy()) continue;
    h = hash_vec3(m.specular, hash_u32(static_cast<uint32_t>(m.type), h));
    for (float v : {m.roughness, m.metallic, m.specular_weight, m.exponent}) h = hash_vec3(glm::vec3(v), h);
    for (uint32_t slot = 0; slot < k_texture_slots; ++slot) {
      const TextureRef& r = m.texture(slot);
      if (!r.used()) continue;
      h = hash_u32(static_cast<uint32_t>(slot), hash_u32(static_cast<uint32_t>(r.texture), h));
      h = hash_vec3(glm::vec3(r.offset, r.rotation), hash_vec3(glm::vec3(r.scale, r.strength), h));
    }
  }
  // UVs, tangents and textures only when there are any (a scene without keeps its old hash).
  if (!scene.uvs.empty()) h = hash_u32(1u, h);
  for (const glm::vec2& uv : scene.uvs) h = hash_vec3(glm::vec3(uv, 0.0f), h);
  if (!scene.tangents.empty()) h = hash_u32(2u, h);
  for (const glm::vec4& t : scene.tangents) h = hash_vec3(glm::vec3(t.w), hash_vec3(glm::vec3(t), h));
  for (const Texture& t : scene.textures) {
    h = hash_u32(t.width, hash_u32(t.height, hash_u32(3u, h)));
    h = hash_u32((t.repeat_s ? 1u : 0u) | (t.repeat_t ? 2u : 0u) | (t.nearest ? 4u : 0u), h);
    h = fnv1a(t.rgba.data(), t.rgba.size(), h);
  }
  h = hash_vec3(scene.sky_radiance, h);
  // Media only when there are any (a scene without keeps its old hash).
  for (const Medium& m : scene.media) {
    h = hash_vec3(m.sigma_a, hash_vec3(m.sigma_s, hash_u32(4u, h)));
    h = hash_vec3(m.box_max, hash_vec3(m.box_min, hash_vec3(glm::vec3(m.g), hash_u32(uint32_t(m.bounds), h))));
    if (m.heterogeneous()) {
      h = hash_vec3(glm::vec3(m.density.dims), hash_u32(5u, h));
      h = fnv1a(m.density.values.data(), m.density.values.size() * sizeof(float), h);
    }
  }
  return h;
}

SceneFeatures scene_features(const Scene& scene) {
  SceneFeatures f;
  f.has_sky = any_positive(scene.sky_radiance);
  // Per triangle only what counts triangles; the rest once per material triangles use.
  std::vector<bool> used(scene.materials.size(), false);
  for (uint32_t id : scene.material_ids) {
    if (any_positive(scene.materials[id].emission)) ++f.emissive_triangle_count;
    used[id] = true;
  }
  f.has_emissive_triangles = f.emissive_triangle_count > 0;
  for (size_t i = 0; i < used.size(); ++i) {
    if (!used[i]) continue;
    const Material& m = scene.materials[i];
    const MaterialType type = effective_type(m);
    f.has_lobe[static_cast<uint32_t>(type)] = true;
    const bool lambert_part = type == MaterialType::diffuse || type == MaterialType::phong ||
                              (type == MaterialType::plastic && m.metallic < 1.0f);
    if (lambert_part && any_positive(m.albedo)) f.has_diffuse = true;
    for (uint32_t slot = 0; slot < k_texture_slots; ++slot) f.has_textures = f.has_textures || scene.has_texture(m.texture(slot));
    f.has_normal_maps = f.has_normal_maps || scene.has_texture(m.normal_texture);
  }
  f.has_textures = f.has_textures && !scene.uvs.empty();
  f.has_normal_maps = f.has_normal_maps && f.has_textures && !scene.tangents.empty();
  f.has_shading_normals = !scene.normals.empty();
  for (const Medium& m : scene.media) {
    if (!m.participates()) continue;
    ++f.media_count;
    if (m.heterogeneous()) ++f.media_grid_count;
  }
  return f;
}

std::vector<std::string> feature_names(const SceneFeatures& features) {
  std::vector<std::string> names;
  if (features.has_sky) names.push_back("sky");
  if (features.has_emissive_triangles) {
    names.push_back("emissive-triangles (" + std::to_string(features.emissive_triangle_count) + ")");
  }
  if (features.has_shading_normals) names.push_back("shading-normals");
  if (features.has_textures) names.push_back("textures");
  if (features.has_normal_maps) names.push_back("normal-maps");
  static const char* const lobe_names[k_material_type_count] = {"", "conductor", "plastic", "phong"};
  for (uint32_t t = 1; t < k_material_type_count; ++t) {
    if (features.has_lobe[t]) names.push_back(lobe_names[t]);
  }
  if (features.has_media()) {
    names.push_back("media (" + std::to_string(features.media_count) +
                    (features.media_grid_count ? ", " + std::to_string(features.media_grid_count) + " with a density grid" : "") + ")");
  }
  if (names.empty()) names.push_back("none");
  return names;
}

}  // namespace icvk
