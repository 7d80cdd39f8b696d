#version 460
// frame_from_normal for each input normal (xyz of a vec4).
#include "unit_dispatch.glsl"
#include "shared/frame.h"

layout(std430, binding = ICVK_BINDING_TEST_INPUT) readonly buffer Normals { vec4 normals[]; };
layout(std430, binding = ICVK_BINDING_TEST_OUTPUT) writeonly buffer Out { FrameSample frames[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  vec3 n = vec3(normals[i].x, normals[i].y, normals[i].z);
  vec3 t, b;
  frame_from_normal(n, t, b);
  frames[i].tangent = vec4(t, 0.0f);
  frames[i].bitangent = vec4(b, 0.0f);
  frames[i].normal = vec4(n, 0.0f);
}
