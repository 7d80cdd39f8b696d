#version 460
// pathtrace_media: pathtrace.comp for scenes with participating media (shared/media.h): the same
// path tracer compiled with ICVK_MEDIA, which also sums the volume AOV. Only a scene with media
// creates this pipeline; every other scene keeps pathtrace.comp's SPIR-V. The density-grid code
// compiles in only with the spec constant c_has_media_grid (lib/scene_features.glsl).
#extension GL_GOOGLE_include_directive : require
#define ICVK_MEDIA 1
#include "shared/layout.h"
#include "shared/types.h"

layout(std430, binding = ICVK_BINDING_MEDIA) readonly buffer Media { GpuMedium media[]; };
layout(std430, binding = ICVK_BINDING_MEDIA_DATA) readonly buffer MediaData { float media_data[]; };
GpuMedium scene_medium(uint i) { return media[i]; }
uint scene_medium_count() { return uint(media.length()); }
float scene_media_data(uint i) { return media_data[i]; }

#include "lib/scene_shading.glsl"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(push_constant) uniform Push { SamplePush pc; };
layout(std430, binding = ICVK_BINDING_ACCUM_COLOR) buffer A0 { vec4 accum_color[]; };
layout(std430, binding = ICVK_BINDING_ACCUM_DIRECT) buffer A1 { vec4 accum_direct[]; };
layout(std430, binding = ICVK_BINDING_ACCUM_VOLUME) buffer A2 { vec4 accum_volume[]; };

void main() {
  uvec2 p = tiled_pixel(pc.invocation_first + flat_invocation_index(), (frame.width + 7u) / 8u);
  if (p.x >= frame.width || p.y >= frame.height) return;
  uint i = p.y * frame.width + p.x;
  vec4 color = accum_color[i];
  vec4 direct = accum_direct[i];
  vec4 volume = accum_volume[i];
  for (uint k = 0u; k < pc.samples_per_dispatch; ++k) {
    PathSample s = media_path_sample(frame, c_features, pc.flags, p.x, p.y, pc.sample_index + k);
    color += vec4(s.color, float(s.rays));
    direct += vec4(s.direct, 0.0);
    volume += vec4(s.volume, 0.0);
  }
  accum_color[i] = color;
  accum_direct[i] = direct;
  accum_volume[i] = volume;
}
