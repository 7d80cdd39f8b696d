#version 460
// For each input key (stream, dimension, sample, seed): output 2i is rng_hash(key), output 2i+1
// the bits of rng_unit_float of each word. The CPU computes the same and compares bitwise.
#include "unit_dispatch.glsl"
#include "shared/rng.h"

layout(std430, binding = ICVK_BINDING_TEST_INPUT) readonly buffer Keys { uvec4 keys[]; };
layout(std430, binding = ICVK_BINDING_TEST_OUTPUT) writeonly buffer Out { uvec4 words[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  uvec4 k = keys[i];
  uvec4 h = rng_hash(k.x, k.y, k.z, k.w);
  words[2u * i] = h;
  words[2u * i + 1u] = floatBitsToUint(vec4(rng_unit_float(h.x), rng_unit_float(h.y), rng_unit_float(h.z), rng_unit_float(h.w)));
}
