#version 460
// cache_splat: the interpolation of the irradiance cache at every pixel's G-buffer point. The
// build bins each record's screen footprint into 8 x 8 pixel tiles (cache_bin.comp); a
// pixel sums w_i E_i(x, n) and w_i over its tile's records in their stored order
// (shared/ic_interpolate.h), so the result is the same bits on every run: no atomics.
// With ICVK_SPEC_IC_SPLAT_VALUE 0 it sums only the weights: the coverage the record selection of
// the coarse-to-fine build reads.
// Output per pixel: ic_splat_point (shared/ic_interpolate.h), 0 on the sky. The metric and the
// interpolation's switches are specialization constants (lib/ic_switches.glsl).
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"
#include "shared/ic_common.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
#include "lib/ic_switches.glsl"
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
  uvec2 p = tiled_pixel(pc.dispatch_first + flat_invocation_index(), (frame.width + 7u) / 8u);
  if (p.x >= frame.width || p.y >= frame.height) return;
  uint i = p.y * frame.width + p.x;
  vec4 gn = g_normal[i];
  if (floatBitsToUint(gn.w) == k_no_hit) {
    result[i] = vec4(0.0);
    return;
  }
  uint tile = (p.y / k_ic_tile_size) * pc.tiles_x + p.x / k_ic_tile_size;
  result[i] = ic_splat_point(g_position[i].xyz, gn.xyz, tile, ic_switched(pc, k_ic_splat_switches), c_with_value,
                             pc.fallback.xyz);
}
