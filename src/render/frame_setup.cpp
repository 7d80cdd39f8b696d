#include "render/frame_setup.h"

#include <cmath>

namespace icvk {

gpu::FrameUniforms frame_uniforms(const Scene& scene, uint32_t width, uint32_t height) {
  const Camera& c = scene.camera;
  gpu::FrameUniforms f{};
  glm::vec3 forward = glm::normalize(c.forward);
  glm::vec3 right = glm::normalize(glm::cross(forward, c.up));
  glm::vec3 up = glm::cross(right, forward);
  float tan_half = std::tan(glm::radians(c.vertical_fov_deg) * 0.5f);
  f.cam_position = c.position;
  f.cam_tan_half_fov = tan_half;
  f.cam_forward = forward;
  f.cam_aspect = static_cast<float>(width) / static_cast<float>(height);
  f.cam_right = right;
  f.cam_pixel_spread = 2.0f * tan_half / static_cast<float>(height);
  f.cam_up = up;
  f.width = width;
  f.height = height;
  f.sky_radiance = scene.sky_radiance;
  f.seed = scene.settings.seed;
  f.max_depth = scene.settings.max_depth;
  f.rr_start_depth = scene.settings.rr_start_depth;
  return f;
}

}  // namespace icvk
