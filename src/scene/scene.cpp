#include "scene/scene.h"

namespace icvk {
namespace {

bool any_positive(const glm::vec3& v) { return v.x > 0.0f || v.y > 0.0f || v.z > 0.0f; }

}  // namespace

SceneFeatures scene_features(const Scene& scene) {
  SceneFeatures f;
  f.has_sky = any_positive(scene.sky_radiance);
  for (uint32_t id : scene.material_ids) {
    if (any_positive(scene.materials[id].emission)) ++f.emissive_triangle_count;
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
