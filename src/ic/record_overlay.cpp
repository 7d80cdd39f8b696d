#include "ic/record_overlay.h"

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "shared/camera.h"
#include "shared/ic_common.h"

namespace icvk {
namespace {

const glm::vec3 k_level_colors[] = {{1.0f, 0.1f, 0.1f}, {1.0f, 0.6f, 0.0f}, {1.0f, 1.0f, 0.0f},
                                    {0.1f, 1.0f, 0.1f}, {0.0f, 0.8f, 1.0f}, {0.3f, 0.3f, 1.0f},
                                    {1.0f, 0.2f, 1.0f}, {1.0f, 1.0f, 1.0f}};

}  // namespace

std::vector<float> record_overlay(const std::vector<float>& rgb, const gpu::FrameUniforms& frame, float accuracy,
                                  const std::vector<gpu::IcRecord>& records) {
  const uint32_t width = frame.width, height = frame.height;
  std::vector<float> out = rgb;
  auto put = [&](int x, int y, const glm::vec3& c) {
    if (x < 0 || y < 0 || x >= int(width) || y >= int(height)) return;
    const size_t i = 3 * (size_t(y) * width + size_t(x));
    out[i] = c.x;
    out[i + 1] = c.y;
    out[i + 2] = c.z;
  };
  for (const gpu::IcRecord& r : records) {
    const glm::vec3 c = k_level_colors[std::min<uint32_t>(r.level_flags & gpu::k_ic_level_mask, 7u)];
    const int cx = int(r.site % width), cy = int(r.site / width);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) put(cx + dx, cy + dy, c);
    // About one step per pixel of the larger semi-axis at the record's depth.
    const float px = r.pixel_width > 0.0f ? accuracy * r.radius_v / r.pixel_width : 0.0f;
    const float reach = std::min(px, float(width + height));
    if (!(reach >= 2.0f)) continue;
    const glm::vec3 u = accuracy * r.radius * r.axis_u;
    const glm::vec3 v = accuracy * r.radius_v * glm::cross(r.normal, r.axis_u);
    const int steps = std::clamp(int(reach * 6.3f), 8, 4096);
    for (int k = 0; k < steps; ++k) {
      const float a = 6.2831853f * float(k) / float(steps);
      glm::vec2 p;
      if (!gpu::camera_project(frame, r.position + std::cos(a) * u + std::sin(a) * v, p)) continue;
      // Far off screen (or a record far outside the scene, from a damaged cache file): nothing to
      // draw, and a float that large would not convert to int.
      if (!(std::fabs(p.x) < 1e6f && std::fabs(p.y) < 1e6f)) continue;
      put(int(std::floor(p.x)), int(std::floor(p.y)), c * 0.6f);
    }
  }
  return out;
}

}  // namespace icvk
