// texture_ranges.h: what values a material's texture takes, read back from the laid-out shading
// data through the shaders' own reads (shared/textures.h), for decisions made once per render:
// the radiance cache's tables span a textured lobe's roughness (host/ic/radiance_tables.cpp).
#pragma once
#include <cstdint>
#include <optional>

#include <glm/glm.hpp>

#include "render/scene_tables.h"

namespace icvk {

// The smallest and largest value of each channel (RGBA in [0, 1], as stored: sRGB colours are not
// made linear) over every pixel of the texture in slot `slot` (shared/texture_layout.h k_slot_*)
// of texture block `block`. Bilinear and nearest sampling only mix pixels, so every sample the
// kernels take lies within. nullopt when the slot holds no texture.
struct TextureRange {
  glm::vec4 lo{1.0f};
  glm::vec4 hi{0.0f};
};
std::optional<TextureRange> material_texture_range(const SceneTables& tables, uint32_t block, uint32_t slot);

// A base-colour texture's stored value made linear, as textured_material does.
glm::vec3 base_color_to_linear(glm::vec3 stored);

}  // namespace icvk
