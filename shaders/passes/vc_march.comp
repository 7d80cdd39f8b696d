#version 460
// vc_march: the light the media scatter towards the camera, from the volumetric radiance records
// (shared/volume_cache.h vc_march): subpixels^2 stratified rays per pixel, each to its first
// surface. Writes per pixel the mean light (xyz) and the fraction of steps no record reached (w).
#extension GL_GOOGLE_include_directive : require
#define ICVK_MEDIA 1
#define ICVK_VC_LOOKUP 1
#include "shared/layout.h"
#include "shared/types.h"

layout(std430, binding = ICVK_BINDING_MEDIA) readonly buffer Media { GpuMedium media[]; };
layout(std430, binding = ICVK_BINDING_MEDIA_DATA) readonly buffer MediaData { float media_data[]; };
layout(std430, binding = ICVK_BINDING_VC_RECORDS) readonly buffer Records { float records[]; };
layout(std430, binding = ICVK_BINDING_VC_CELLS) readonly buffer Cells { uint cells[]; };
layout(std430, binding = ICVK_BINDING_VC_ENTRIES) readonly buffer Entries { uint entries[]; };
GpuMedium scene_medium(uint i) { return media[i]; }
uint scene_medium_count() { return uint(media.length()); }
float scene_media_data(uint i) { return media_data[i]; }
float vc_record_float(uint i) { return records[i]; }
uint vc_cell_first(uint cell) { return cells[cell]; }
uint vc_cell_entry(uint j) { return entries[j]; }

#include "lib/scene_shading.glsl"
#include "shared/volume_cache.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(push_constant) uniform Push { VcPush pc; };
layout(std430, binding = ICVK_BINDING_VC_VOLUME) writeonly buffer Volume { vec4 volume[]; };
layout(std430, binding = ICVK_BINDING_VC_SUMS) writeonly buffer RayCounts { uint ray_counts[]; };

void main() {
  uvec2 p = tiled_pixel(flat_invocation_index(), (frame.width + 7u) / 8u);
  if (p.x >= frame.width || p.y >= frame.height) return;
  uint stream = p.y * frame.width + p.x;
  uint rays = 0u;
  volume[stream] = vc_pixel(frame, c_features, pc, p.x, p.y, rays);
  ray_counts[stream] = rays;
}
