#version 460
// Deliberately long kernels for the submission tests.
//   params.param1 == 0: params.param0 rounds of hashing per thread (keep it below 65536: lavapipe
//     ends any loop after 65535 iterations).
//   params.param1 == 1: poll word 0 of binding 0 until the host writes a non-zero flag there, at
//     most params.param0 times per thread, after setting word 1 ("started"). lavapipe caps the loop
//     iterations of one invocation at 65535 in total, so there a long wait comes from many
//     workgroups, each of which returns at once when the flag is set.
//   params.param1 == 2, 3: sequential and nested loops, for the loop-cap test.
// result[i] = (hash words..., iterations done).
#include "unit_dispatch.glsl"
#include "shared/rng.h"

layout(std430, binding = ICVK_BINDING_TEST_INPUT) coherent volatile buffer Flag {
  uint flag;
  uint started;
};
layout(std430, binding = ICVK_BINDING_TEST_OUTPUT) writeonly buffer Out { uvec4 result[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  uvec4 h = uvec4(i, params.seed, 0u, 0u);
  uint iterations = 0u;
  if (params.param1 == 0u) {
    for (uint r = 0u; r < params.param0; ++r) {
      h = pcg4d(h);
      iterations++;
    }
  } else if (params.param1 == 2u) {  // two loops one after the other, param0 iterations each
    for (uint r = 0u; r < params.param0; ++r) iterations++;
    for (uint r = 0u; r < params.param0; ++r) iterations++;
  } else if (params.param1 == 3u) {  // param0 x 1000 nested iterations
    for (uint r = 0u; r < params.param0; ++r)
      for (uint q = 0u; q < 1000u; ++q) iterations++;
  } else {
    started = 1u;
    for (uint r = 0u; r < params.param0 && flag == 0u; ++r) iterations++;
  }
  result[i] = uvec4(h.x, h.y, h.z, iterations);
}
