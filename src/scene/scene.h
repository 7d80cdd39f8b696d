// scene.h: the scene as plain data, independent of any file format or GPU layout.
// Loaded by src/scene/scene_loader.h; flattened for the GPU by host/ and for the CPU reference by
// src/render/. Documented for users in docs/scene-format.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace icvk {

// The largest image a camera (scene file or `icvk render --resolution`) may ask for.
constexpr uint32_t k_max_image_side = 16384;
constexpr uint64_t k_max_image_pixels = uint64_t{1} << 26;

struct Camera {
  glm::vec3 position{0.0f, 0.0f, 1.0f};
  glm::vec3 forward{0.0f, 0.0f, -1.0f};  // unit length
  glm::vec3 up{0.0f, 1.0f, 0.0f};        // unit length, orthogonal to forward
  float vertical_fov_deg = 45.0f;        // full vertical angle, in (0, 180)
  uint32_t width = 512;
  uint32_t height = 512;
};

struct Material {
  std::string name;
  glm::vec3 albedo{0.8f};    // diffuse reflectance, each channel in [0, 1]
  glm::vec3 emission{0.0f};  // emitted radiance, from the front face only (counter-clockwise winding)
  // Later issues add a glossy lobe and a participating medium here; docs/scene-format.md reserves
  // their JSON keys ("glossy", "medium").
};

struct RenderSettings {
  uint32_t spp = 64;             // samples per pixel of the path tracer
  uint32_t max_depth = 8;        // path vertices after the camera ray
  uint32_t rr_start_depth = 3;   // Russian roulette from this depth on
  uint32_t seed = 0;
};

// A triangle soup. Triangle t has vertices positions[3t], [3t+1], [3t+2] (counter-clockwise seen
// from its front), optional shading normals at the same indices, and material material_ids[t].
struct Scene {
  std::string name;                   // the file's stem: "cornell-box"
  std::filesystem::path source;       // the file it was loaded from
  Camera camera;
  std::vector<Material> materials;
  std::vector<glm::vec3> positions;   // 3 per triangle
  std::vector<glm::vec3> normals;     // empty, or 3 per triangle (unit length)
  std::vector<uint32_t> material_ids; // 1 per triangle, < materials.size()
  glm::vec3 sky_radiance{0.0f};       // uniform environment radiance seen by rays that escape
  bool camera_framed = false;         // the camera came from framed_camera(), not the file
  RenderSettings settings;
  size_t dropped_degenerate = 0;      // zero-area triangles dropped while loading

  size_t triangle_count() const { return material_ids.size(); }
};

// Which effects a scene calls for. Passes and specialization constants follow from it, so a scene
// never pays for code it does not need.
struct SceneFeatures {
  bool has_sky = false;                 // sky_radiance is non-zero
  bool has_emissive_triangles = false;  // some triangle's material emits
  uint32_t emissive_triangle_count = 0;
  bool has_shading_normals = false;     // some triangle has interpolated vertex normals
  bool has_diffuse = false;             // some triangle's material reflects light (albedo > 0): irradiance records
  // Later: has_glossy (radiance records), has_media (volume records).
};

// A hash of what light transport in the scene depends on: triangles (positions, shading normals,
// material ids), materials (albedo, emission) and the sky; not the camera. Byte-order fixed, so
// the same scene hashes alike everywhere (cache files store it).
uint64_t scene_content_hash(const Scene& scene);

SceneFeatures scene_features(const Scene& scene);
// Human-readable list, e.g. {"sky", "emissive-triangles (2)"}; {"none"} for a scene with no
// light and no shading normals (it loads, and renders black).
std::vector<std::string> feature_names(const SceneFeatures& features);

}  // namespace icvk
