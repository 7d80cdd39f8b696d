#version 460
// primary: the G-buffer, one camera ray through each pixel centre.
#extension GL_GOOGLE_include_directive : require
#include "lib/scene_shading.glsl"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(push_constant) uniform Push { SamplePush pc; };
layout(std430, binding = ICVK_BINDING_GBUFFER_POSITION) writeonly buffer G0 { vec4 g_position[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) writeonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_GEOMETRY) writeonly buffer G2 { vec4 g_geometry[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_ALBEDO) writeonly buffer G3 { vec4 g_albedo[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_SURFACE) writeonly buffer G4 { vec4 g_surface[]; };

void main() {
  uvec2 p = tiled_pixel(flat_invocation_index(), (frame.width + 7u) / 8u);
  if (p.x >= frame.width || p.y >= frame.height) return;
  uint i = p.y * frame.width + p.x;
  GBufferTexel g = primary_gbuffer(frame, c_features, p.x, p.y);
  g_position[i] = g.position_depth;
  g_normal[i] = g.normal_material;
  g_geometry[i] = g.geometry_cone;
  g_albedo[i] = g.albedo_emission;
  // Only a scene with textures has a pixel-sized surface buffer.
  if ((c_features & k_feature_textures) != 0u) g_surface[i] = g.surface;
}
