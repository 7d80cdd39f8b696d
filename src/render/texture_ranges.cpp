#include "render/texture_ranges.h"

#include "render/cpu_shading.h"
#include "shared/textures.h"

namespace icvk {

std::optional<TextureRange> material_texture_range(const SceneTables& tables, uint32_t block, uint32_t slot) {
  if (block == 0u || size_t{block} + 2u * slot >= tables.shading_normals.size()) return std::nullopt;
  const glm::uvec4 ref = tables.shading_normals[block + 2u * slot];
  if (ref.x == gpu::k_no_texture || ref.x >= tables.shading_normals.size()) return std::nullopt;
  CpuShadingBinding binding(tables);
  const glm::uvec4 header = gpu::scene_data_texel(ref.x);
  TextureRange r;
  for (int y = 0; y < int(header.z); ++y) {
    for (int x = 0; x < int(header.y); ++x) {
      const glm::vec4 p = gpu::texture_pixel(header, x, y);
      r.lo = glm::min(r.lo, p);
      r.hi = glm::max(r.hi, p);
    }
  }
  return r;
}

glm::vec3 base_color_to_linear(glm::vec3 stored) { return gpu::srgb_to_linear(stored); }

}  // namespace icvk
