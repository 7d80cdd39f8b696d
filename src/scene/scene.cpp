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
  for (const Material& m : scene.materials) h = hash_vec3(m.emission, hash_vec3(m.albedo, h));
  return hash_vec3(scene.sky_radiance, h);
}

SceneFeatures scene_features(const Scene& scene) {
  SceneFeatures f;
  f.has_sky = any_positive(scene.sky_radiance);
  for (uint32_t id : scene.material_ids) {
    if (any_positive(scene.materials[id].emission)) ++f.emissive_triangle_count;
    if (any_positive(scene.materials[id].albedo)) f.has_diffuse = true;
  }
  f.has_emissive_triangles = f.emissive_triangle_count > 0;
  f.has_shading_normals = !scene.normals.empty();
  return f;
}

std::vector<std::string> feature_names(const SceneFeatures& features) {
  std::vector<std::string> names;
  if (features.has_sky) names.push_back("sky");
  if (features.has_emissive_triangles) {
    names.push_back("emissive-triangles (" + std::to_string(features.emissive_triangle_count) + ")");
  }
  if (features.has_shading_normals) names.push_back("shading-normals");
  if (names.empty()) names.push_back("none");
  return names;
}

}  // namespace icvk
