// texture_tables.h: the shading data that textured materials read (shaders/shared/textures.h):
// each triangle's UVs and tangents in BVH leaf order, the textures, fitted to a device-memory
// budget, and the materials' texture blocks. Appended to SceneTables::shading_normals.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "shared/types.h"

namespace icvk {

struct TextureTableStats {
  uint32_t textures = 0;        // textures materials use
  uint32_t downscaled = 0;      // of those, halved (box filter) to fit the budget
  uint64_t bytes = 0;           // their pixels as stored on the device
  uint64_t budget = 0;          // the budget they had to fit (RenderSettings::texture_budget_mb)
  std::vector<std::string> sizes;  // "name WxH" (and "from WxH" when downscaled), for --stats
};

// Appends the surface attributes (5 texels per BVH triangle; `leaf_original[i]` is BVH triangle i's
// index in the scene), the textures and the texture blocks to `texels`, and sets each material's
// texture_block. Returns the surface attributes' first texel (FrameUniforms::surface_base).
uint32_t append_texture_tables(const Scene& scene, const std::vector<uint32_t>& leaf_original, std::vector<glm::uvec4>& texels,
                               std::vector<gpu::GpuMaterial>& materials, TextureTableStats& stats);

// The textures halved, largest first, until their pixels fit `budget` bytes (at least 1x1 each).
std::vector<Texture> fit_texture_budget(std::vector<Texture> textures, uint64_t budget, uint32_t* downscaled);

}  // namespace icvk
