// textures.h: UVs, tangents and textures, read from the shading-data texel buffer
// (render/scene_tables.cpp lays it out), the same code on the GPU and the CPU.
//
// The includer defines uvec4 scene_data_texel(uint index). In that buffer:
//   - at FrameUniforms.surface_base + 5 t, triangle t's (BVH leaf order) corner attributes:
//     (u0, v0, u1, v1), (u2, v2, -, -), then tangents (x, y, z, w = bitangent sign) of its 3 corners;
//   - a texture's header texel: (first texel, width, height, k_texture_* flags), its RGBA8 pixels
//     after it, four to a texel (pixel i in word i % 4 of texel first + i / 4), rows from the top;
//   - a material's texture block at GpuMaterial.texture_block: 2 texels per slot (k_slot_*):
//     (header texel or k_no_texture, strength, m00, m01), (m10, m11, t0, t1), the UV transform
//     uv' = M uv + t (KHR_texture_transform, composed on the host) and the normal map's scale.
#ifndef ICVK_SHARED_TEXTURES_H
#define ICVK_SHARED_TEXTURES_H
#include "prelude.h"
#include "features.h"
#include "texture_layout.h"
#include "types.h"

ICVK_BEGIN

INLINE vec2 bits_vec2(uint a, uint b) { return vec2(uintBitsToFloat(a), uintBitsToFloat(b)); }

// The surface point's UV from triangle prim's corners and the barycentrics of corners 1 and 2.
INLINE vec2 surface_uv(uint surface_base, uint prim, float b1, float b2) {
  uvec4 a = scene_data_texel(surface_base + k_surface_texels * prim);
  uvec4 c = scene_data_texel(surface_base + k_surface_texels * prim + 1u);
  return (1.0f - b1 - b2) * bits_vec2(a.x, a.y) + b1 * bits_vec2(a.z, a.w) + b2 * bits_vec2(c.x, c.y);
}

INLINE vec4 surface_tangent(uint surface_base, uint prim, float b1, float b2) {
  uint base = surface_base + k_surface_texels * prim + 2u;
  uvec4 t0 = scene_data_texel(base);
  uvec4 t1 = scene_data_texel(base + 1u);
  uvec4 t2 = scene_data_texel(base + 2u);
  vec3 t = (1.0f - b1 - b2) * vec3(uintBitsToFloat(t0.x), uintBitsToFloat(t0.y), uintBitsToFloat(t0.z)) +
           b1 * vec3(uintBitsToFloat(t1.x), uintBitsToFloat(t1.y), uintBitsToFloat(t1.z)) +
           b2 * vec3(uintBitsToFloat(t2.x), uintBitsToFloat(t2.y), uintBitsToFloat(t2.z));
  return vec4(t, uintBitsToFloat(t0.w) < 0.0f ? -1.0f : 1.0f);
}

// One pixel of a texture (header texel h), as [0, 1] RGBA.
INLINE vec4 texture_pixel(uvec4 h, int x, int y) {
  uint i = uint(y) * h.y + uint(x);
  uvec4 t = scene_data_texel(h.x + i / 4u);
  uint shift = i % 4u;
  uint word = shift == 0u ? t.x : (shift == 1u ? t.y : (shift == 2u ? t.z : t.w));
  return vec4(float(word & 255u), float((word >> 8u) & 255u), float((word >> 16u) & 255u), float(word >> 24u)) *
         (1.0f / 255.0f);
}

INLINE int wrap_texel(int i, int size, bool clamp_edge) {
  if (clamp_edge) return clamp(i, 0, size - 1);
  int m = i % size;
  return m < 0 ? m + size : m;
}

// Samples texture header h at uv: bilinear (or nearest) with the sampler's wrap, texel centres at
// (i + 0.5) / size as glTF (and OpenGL) place them.
INLINE vec4 sample_texture(uvec4 h, vec2 uv) {
  int w = int(h.y);
  int ht = int(h.z);
  bool cs = (h.w & k_texture_clamp_s) != 0u;
  bool ct = (h.w & k_texture_clamp_t) != 0u;
  // Far-off UVs (a huge transform, a wild vertex) stay finite: the fraction keeps repeat exact.
  vec2 p = vec2(cs ? clamp(uv.x, 0.0f, 1.0f) : uv.x - floor(uv.x), ct ? clamp(uv.y, 0.0f, 1.0f) : uv.y - floor(uv.y));
  p = p * vec2(float(w), float(ht));
  if ((h.w & k_texture_nearest) != 0u) {
    return texture_pixel(h, wrap_texel(int(floor(p.x)), w, cs), wrap_texel(int(floor(p.y)), ht, ct));
  }
  p -= vec2(0.5f);
  vec2 f = p - floor(p);
  int x0 = int(floor(p.x));
  int y0 = int(floor(p.y));
  int xa = wrap_texel(x0, w, cs);
  int xb = wrap_texel(x0 + 1, w, cs);
  int ya = wrap_texel(y0, ht, ct);
  int yb = wrap_texel(y0 + 1, ht, ct);
  vec4 top = mix(texture_pixel(h, xa, ya), texture_pixel(h, xb, ya), f.x);
  vec4 bottom = mix(texture_pixel(h, xa, yb), texture_pixel(h, xb, yb), f.x);
  return mix(top, bottom, f.y);
}

// Slot `slot` of a material's texture block: the texture's value at uv (transformed), or
// `fallback` when the slot is empty. strength returns the normal map's scale.
INLINE vec4 material_texture(uint block, uint slot, vec2 uv, vec4 fallback, OUT(float) strength) {
  uvec4 a = scene_data_texel(block + 2u * slot);
  strength = uintBitsToFloat(a.y);
  if (a.x == k_no_texture) return fallback;
  uvec4 b = scene_data_texel(block + 2u * slot + 1u);
  vec2 st = vec2(uintBitsToFloat(a.z) * uv.x + uintBitsToFloat(a.w) * uv.y + uintBitsToFloat(b.z),
                 uintBitsToFloat(b.x) * uv.x + uintBitsToFloat(b.y) * uv.y + uintBitsToFloat(b.w));
  return sample_texture(scene_data_texel(a.x), st);
}

// sRGB transfer function to linear (IEC 61966-2-1), per channel.
INLINE float srgb_channel_to_linear(float c) {
  return c <= 0.04045f ? c * (1.0f / 12.92f) : pow((c + 0.055f) * (1.0f / 1.055f), 2.4f);
}

INLINE vec3 srgb_to_linear(vec3 c) {
  return vec3(srgb_channel_to_linear(c.x), srgb_channel_to_linear(c.y), srgb_channel_to_linear(c.z));
}

// The material at a surface point of UV uv: glTF's factors times its textures (base colour and
// emissive in sRGB, metallic-roughness linear: G roughness, B metallic).
INLINE GpuMaterial textured_material(uint features, GpuMaterial m, vec2 uv) {
  if ((features & k_feature_textures) == 0u || m.texture_block == 0u) return m;
  float strength;
  vec4 base = material_texture(m.texture_block, k_slot_base_color, uv, vec4(-1.0f), strength);
  if (base.x >= 0.0f) m.albedo *= srgb_to_linear(vec3(base.x, base.y, base.z));
  vec4 mr = material_texture(m.texture_block, k_slot_metallic_roughness, uv, vec4(-1.0f), strength);
  if (mr.x >= 0.0f) {
    m.roughness *= mr.y;
    m.metallic *= mr.z;
  }
  vec4 em = material_texture(m.texture_block, k_slot_emissive, uv, vec4(-1.0f), strength);
  if (em.x >= 0.0f) m.emission *= srgb_to_linear(vec3(em.x, em.y, em.z));
  return m;
}

// The shading normal bent by the material's normal map (tangent space, glTF: +Y up in the
// texture, n = normalize((2 rgb - 1) * (scale, scale, 1))), in the frame of the interpolated
// normal ns and tangent t (w: bitangent sign). ns is returned unchanged without a normal map or
// when the tangent is degenerate.
INLINE vec3 normal_mapped(uint features, GpuMaterial m, vec2 uv, vec3 ns, vec4 t) {
  if ((features & k_feature_normal_maps) == 0u || m.texture_block == 0u) return ns;
  float strength;
  vec4 tex = material_texture(m.texture_block, k_slot_normal, uv, vec4(-1.0f), strength);
  if (tex.x < 0.0f) return ns;
  vec3 tangent = vec3(t.x, t.y, t.z);
  tangent -= ns * dot(ns, tangent);  // Gram-Schmidt: interpolation bends it off the normal
  float len = length(tangent);
  if (!(len > 1e-6f)) return ns;
  tangent /= len;
  vec3 bitangent = cross(ns, tangent) * t.w;
  vec3 local = vec3((2.0f * tex.x - 1.0f) * strength, (2.0f * tex.y - 1.0f) * strength, 2.0f * tex.z - 1.0f);
  vec3 n = tangent * local.x + bitangent * local.y + ns * local.z;
  float nl = length(n);
  return nl > 0.0f ? n / nl : ns;
}

ICVK_END
#endif
