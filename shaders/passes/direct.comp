#version 460
// direct: adds samples of direct lighting at each pixel's G-buffer surface (emission seen, NEE
// and a BSDF-sampled ray, MIS-combined) to the running sums.
#extension GL_GOOGLE_include_directive : require
#include "lib/scene_shading.glsl"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(push_constant) uniform Push { SamplePush pc; };
layout(std430, binding = ICVK_BINDING_GBUFFER_POSITION) readonly buffer G0 { vec4 g_position[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) readonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_GEOMETRY) readonly buffer G2 { vec4 g_geometry[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_ALBEDO) readonly buffer G3 { vec4 g_albedo[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_SURFACE) readonly buffer G4 { vec4 g_surface[]; };
layout(std430, binding = ICVK_BINDING_ACCUM_COLOR) buffer A0 { vec4 accum_color[]; };
layout(std430, binding = ICVK_BINDING_ACCUM_DIRECT) buffer A1 { vec4 accum_direct[]; };

void main() {
  uvec2 p = tiled_pixel(pc.invocation_first + flat_invocation_index(), (frame.width + 7u) / 8u);
  if (p.x >= frame.width || p.y >= frame.height) return;
  uint i = p.y * frame.width + p.x;
  GBufferTexel g;
  g.position_depth = g_position[i];
  g.normal_material = g_normal[i];
  g.geometry_cone = g_geometry[i];
  g.albedo_emission = g_albedo[i];
  g.surface = (c_features & k_feature_textures) != 0u ? g_surface[i] : vec4(0.0);
  vec4 color = accum_color[i];
  vec4 direct = accum_direct[i];
  for (uint k = 0u; k < pc.samples_per_dispatch; ++k) {
    PathSample s = direct_sample(frame, c_features, pc.flags, p.x, p.y, pc.sample_index + k, g);
    color += vec4(s.color, float(s.rays));
    direct += vec4(s.direct, 0.0);
  }
  accum_color[i] = color;
  accum_direct[i] = direct;
}
