#include "ic/record_overlay.h"

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "shared/ic_common.h"

namespace icvk {
namespace {

const glm::vec3 k_level_colors[] = {{1.0f, 0.1f, 0.1f}, {1.0f, 0.6f, 0.0f}, {1.0f, 1.0f, 0.0f},
                                    {0.1f, 1.0f, 0.1f}, {0.0f, 0.8f, 1.0f}, {0.3f, 0.3f, 1.0f},
                                    {1.0f, 0.2f, 1.0f}, {1.0f, 1.0f, 1.0f}};

}  // namespace

std::vector<float> record_overlay(const std::vector<float>& rgb, uint32_t width, uint32_t height, float accuracy,
                                  const std::vector<gpu::IcRecord>& records) {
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
    // The footprint's radius in pixels at the record's depth; at most the image's diagonal.
    const float px = r.pixel_width > 0.0f ? accuracy * r.radius / r.pixel_width : 0.0f;
    const float radius = std::min(px, float(width + height));
    if (!(radius >= 2.0f)) continue;
    const int steps = std::clamp(int(radius * 6.3f), 8, 4096);
    for (int k = 0; k < steps; ++k) {
      const float a = 6.2831853f * float(k) / float(steps);
      put(int(std::lround(float(cx) + 0.5f + radius * std::cos(a) - 0.5f)),
          int(std::lround(float(cy) + 0.5f + radius * std::sin(a) - 0.5f)), c * 0.6f);
    }
  }
  return out;
}

}  // namespace icvk
