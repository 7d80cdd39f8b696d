#include "render/frame_setup.h"

#include <cmath>

#include "shared/features.h"

namespace icvk {

gpu::FrameUniforms camera_uniforms(const Scene& scene, uint32_t width, uint32_t height) {
  const Camera& c = scene.camera;
  gpu::FrameUniforms f{};
  const glm::vec3 forward = glm::normalize(c.forward);
  const glm::vec3 right = glm::normalize(glm::cross(forward, c.up));
  const glm::vec3 up = glm::cross(right, forward);
  const float tan_half = std::tan(glm::radians(c.vertical_fov_deg) * 0.5f);
  f.cam_position = c.position;
  f.cam_tan_half_fov = tan_half;
  f.cam_forward = forward;
  f.cam_aspect = static_cast<float>(width) / static_cast<float>(height);
  f.cam_right = right;
  f.cam_pixel_spread = 2.0f * tan_half / static_cast<float>(height);
  f.cam_up = up;
  f.width = width;
  f.height = height;
  return f;
}

gpu::FrameUniforms frame_uniforms(const Scene& scene, const SceneTables& tables, const RenderOptions& options) {
  gpu::FrameUniforms f = camera_uniforms(scene, options.width, options.height);
  f.sky_radiance = scene.sky_radiance;
  f.seed = options.seed;
  f.pixel_centres = options.pixel_centres ? 1u : 0u;
  f.surface_base = tables.surface_base;
  f.max_depth = effective_max_depth(options);
  f.rr_start_depth = options.rr_start_depth;
  const bool has_lights = (tables.feature_mask & gpu::k_feature_lights) != 0u;
  f.light_count = has_lights ? static_cast<uint32_t>(tables.lights.size()) : 0u;
  f.light_total_power = tables.total_light_power;
  f.scene_radius = tables.scene_radius;
  // The tables may be translated toward the world origin (SceneTables::origin): so is the camera.
  f.cam_position = glm::vec3(glm::dvec3(scene.camera.position) - tables.origin);
  return f;
}

}  // namespace icvk
