#version 460
// pathtrace: adds samples [sample_index, sample_index + samples_per_dispatch) of the reference
// path tracer to each pixel's running sums (one invocation owns a pixel: deterministic sums).
#extension GL_GOOGLE_include_directive : require
#include "lib/scene_shading.glsl"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(push_constant) uniform Push { SamplePush pc; };
layout(std430, binding = ICVK_BINDING_ACCUM_COLOR) buffer A0 { vec4 accum_color[]; };
layout(std430, binding = ICVK_BINDING_ACCUM_DIRECT) buffer A1 { vec4 accum_direct[]; };

void main() {
  uvec2 p = tiled_pixel(pc.invocation_first + flat_invocation_index(), (frame.width + 7u) / 8u);
  if (p.x >= frame.width || p.y >= frame.height) return;
  uint i = p.y * frame.width + p.x;
  vec4 color = accum_color[i];
  vec4 direct = accum_direct[i];
  for (uint k = 0u; k < pc.samples_per_dispatch; ++k) {
    PathSample s = path_trace_sample(frame, c_features, p.x, p.y, pc.sample_index + k);
    color += vec4(s.color, float(s.rays));
    direct += vec4(s.direct, 0.0);
  }
  accum_color[i] = color;
  accum_direct[i] = direct;
}
