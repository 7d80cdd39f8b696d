// texture_layout.h: the constants of the shading data's texture layout (shared/textures.h reads
// it, render/texture_tables.cpp writes it).
#ifndef ICVK_SHARED_TEXTURE_LAYOUT_H
#define ICVK_SHARED_TEXTURE_LAYOUT_H
#include "prelude.h"

ICVK_BEGIN

const uint k_no_texture = 0xffffffffu;
const uint k_texture_clamp_s = 1u;
const uint k_texture_clamp_t = 2u;
const uint k_texture_nearest = 4u;
const uint k_slot_base_color = 0u;
const uint k_slot_metallic_roughness = 1u;
const uint k_slot_normal = 2u;
const uint k_slot_emissive = 3u;
const uint k_texture_block_texels = 8u;
const uint k_surface_texels = 5u;

ICVK_END
#endif
