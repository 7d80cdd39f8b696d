#include "render/media_tables.h"

#include <algorithm>


namespace icvk {

std::vector<float> brick_majorants(const DensityGrid& grid, uint32_t brick_voxels, glm::uvec3& bricks) {
  bricks = (grid.dims + glm::uvec3(brick_voxels - 1)) / brick_voxels;
  std::vector<float> majorant(size_t{bricks.x} * bricks.y * bricks.z, 0.0f);
  // Each voxel raises the bricks whose interpolation reaches it: brick b reaches voxels
  // [b B - 1, (b + 1) B], so voxel i is reached by ceil(i / B) - 1 <= b <= floor((i + 1) / B).
  const auto brick_range = [&](uint32_t i, uint32_t count, uint32_t& lo, uint32_t& hi) {
    lo = (i + brick_voxels - 1) / brick_voxels;
    lo = lo > 0 ? lo - 1 : 0u;
    hi = std::min(count - 1, (i + 1) / brick_voxels);
  };
  for (uint32_t z = 0; z < grid.dims.z; ++z) {
    uint32_t z0, z1;
    brick_range(z, bricks.z, z0, z1);
    for (uint32_t y = 0; y < grid.dims.y; ++y) {
      uint32_t y0, y1;
      brick_range(y, bricks.y, y0, y1);
      for (uint32_t x = 0; x < grid.dims.x; ++x) {
        const float v = grid.values[(size_t{z} * grid.dims.y + y) * grid.dims.x + x];
        if (!(v > 0.0f)) continue;
        uint32_t x0, x1;
        brick_range(x, bricks.x, x0, x1);
        for (uint32_t bz = z0; bz <= z1; ++bz)
          for (uint32_t by = y0; by <= y1; ++by)
            for (uint32_t bx = x0; bx <= x1; ++bx) {
              float& m = majorant[(size_t{bz} * bricks.y + by) * bricks.x + bx];
              m = std::max(m, v);
            }
      }
    }
  }
  return majorant;
}

void append_media_tables(const Scene& scene, const glm::dvec3& origin, std::vector<gpu::GpuMedium>& media,
                         std::vector<float>& data) {
  for (const Medium& m : scene.media) {
    if (!m.participates()) continue;
    gpu::GpuMedium g{};
    g.sigma_s = m.sigma_s;
    g.sigma_a = m.sigma_a;
    g.g = m.g;
    g.bounds = static_cast<uint32_t>(m.bounds);
    g.box_min = glm::vec3(glm::dvec3(m.box_min) - origin);
    g.box_max = glm::vec3(glm::dvec3(m.box_max) - origin);
    g.grid_offset = gpu::k_no_grid;
    if (m.heterogeneous()) {
      g.grid_offset = static_cast<uint32_t>(data.size());
      g.grid_dims = glm::uvec4(m.density.dims, k_media_brick_voxels);
      data.insert(data.end(), m.density.values.begin(), m.density.values.end());
      glm::uvec3 bricks;
      const std::vector<float> majorant = brick_majorants(m.density, k_media_brick_voxels, bricks);
      g.brick_dims = glm::uvec4(bricks, static_cast<uint32_t>(data.size()));
      data.insert(data.end(), majorant.begin(), majorant.end());
    }
    media.push_back(g);
  }
}

}  // namespace icvk
