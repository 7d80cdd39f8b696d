#pragma once
// Synthetic triangle soups and ray sets for traversal tests.
#include <cstdint>
#include <random>
#include <vector>

#include <glm/glm.hpp>

#include "shared/types.h"

namespace icvk::test {

struct TriangleSoup {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> materials;
};

// Mostly small random triangles in [0, 1]^3 (every 97th large), scaled and offset.
inline TriangleSoup random_soup(uint32_t count, float scale, glm::vec3 offset, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  TriangleSoup s;
  for (uint32_t t = 0; t < count; ++t) {
    glm::vec3 c(u(rng), u(rng), u(rng));
    float size = (t % 97 == 0) ? 0.5f : 0.03f;
    for (int v = 0; v < 3; ++v)
      s.positions.push_back(offset + scale * (c + size * glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f)));
    s.materials.push_back(t % 5);
  }
  return s;
}

// Rays from random points in [lo, hi] in random directions (every 7th along +-z, so 1/0 appears).
inline std::vector<gpu::RayDesc> random_rays(uint32_t count, glm::vec3 lo, glm::vec3 hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<gpu::RayDesc> rays(count);
  for (uint32_t k = 0; k < count; ++k) {
    glm::vec3 o = lo + (hi - lo) * glm::vec3(u(rng), u(rng), u(rng));
    glm::vec3 d = glm::normalize(glm::vec3(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f));
    if (k % 7 == 0) d = glm::vec3(0.0f, 0.0f, (k % 2) ? 1.0f : -1.0f);
    rays[k] = {o, 0.0f, d, 1e30f};
  }
  return rays;
}

}  // namespace icvk::test
