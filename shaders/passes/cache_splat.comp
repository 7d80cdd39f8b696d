#version 460
// cache_splat: the interpolation of the irradiance cache at every pixel's G-buffer point. The
// host bins each record's screen footprint into 16 x 16 pixel tiles (src/ic/tile_bins.cpp); a
// pixel sums w_i E_i(x, n) and w_i over its tile's records in their stored order
// (shared/ic_interpolate.h), so the result is the same bits on every run: no atomics.
// With ICVK_SPEC_IC_SPLAT_VALUE 0 it sums only the weights: the coverage the record selection of
// the coarse-to-fine build reads.
// Output per pixel: xyz the interpolated E (or the fallback where no record reaches: the nearest
// record's E, else pc.fallback), w the sum of weights (0 there, and on the sky).
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"
#include "shared/ic_common.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(constant_id = ICVK_SPEC_IC_SPLAT_VALUE) const bool c_with_value = true;
layout(push_constant) uniform Push { IcPush pc; };
layout(std140, binding = ICVK_BINDING_FRAME) uniform Frame { FrameUniforms frame; };
layout(std430, binding = ICVK_BINDING_GBUFFER_POSITION) readonly buffer G0 { vec4 g_position[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) readonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_IC_RECORDS) readonly buffer Records { IcRecord records[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_RANGES) readonly buffer Ranges { uint tile_offsets[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_ENTRIES) readonly buffer Entries { uint tile_entries[]; };
layout(std430, binding = ICVK_BINDING_IC_RESULT) writeonly buffer Result { vec4 result[]; };

IcRecord ic_record(uint i) { return records[i]; }
uint ic_tile_entry(uint i) { return tile_entries[i]; }
uvec2 ic_tile_range(uint tile) { return uvec2(tile_offsets[tile], tile_offsets[tile + 1u]); }

#include "shared/ic_interpolate.h"
#include "shared/bvh_layout.h"
#include "shared/pixel_tiles.h"

void main() {
  uvec2 p = tiled_pixel(flat_invocation_index(), (frame.width + 7u) / 8u);
  if (p.x >= frame.width || p.y >= frame.height) return;
  uint i = p.y * frame.width + p.x;
  vec4 gn = g_normal[i];
  if (floatBitsToUint(gn.w) == k_no_hit) {
    result[i] = vec4(0.0);
    return;
  }
  vec3 x = g_position[i].xyz;
  uint tile = (p.y / k_ic_tile_size) * pc.tiles_x + p.x / k_ic_tile_size;
  uint nearest;
  vec4 s = ic_interpolate(x, gn.xyz, tile, pc, c_with_value, nearest);
  if (!c_with_value) {
    result[i] = vec4(0.0, 0.0, 0.0, s.w);
    return;
  }
  if (s.w > 0.0) {
    result[i] = vec4(s.xyz / s.w, s.w);
  } else {
    result[i] = vec4(nearest != k_ic_no_record ? records[nearest].irradiance : pc.fallback.xyz, 0.0);
  }
}
