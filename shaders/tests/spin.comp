#version 460
// A deliberately long kernel for the timeout test: params.param0 rounds of hashing per thread.
#include "unit_dispatch.glsl"
#include "shared/rng.h"

layout(std430, binding = ICVK_BINDING_TEST_INPUT) readonly buffer Unused { uint unused[]; };
layout(std430, binding = ICVK_BINDING_TEST_OUTPUT) writeonly buffer Out { uvec4 result[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  uvec4 h = uvec4(i, params.seed, 0u, 0u);
  for (uint r = 0u; r < params.param0; ++r) h = pcg4d(h);
  result[i] = h;
}
