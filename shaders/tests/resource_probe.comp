#version 460
// Exercises the resource kinds of the host layer in one small kernel: a uniform texel buffer
// (RGBA32UI, read with texelFetch), a storage buffer and a storage image, plus a
// specialization constant. out[i] = texel[i] * k_scale; image texel (i % w, i / w) = (i, k_scale, 0, 1).
#include "unit_dispatch.glsl"

layout(constant_id = 1) const uint k_scale = 1u;
layout(binding = 0) uniform usamplerBuffer texels;
layout(std430, binding = 1) writeonly buffer Out { uvec4 values[]; };
layout(binding = 2, rgba32f) uniform writeonly image2D target;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  values[i] = texelFetch(texels, int(i)) * k_scale;
  uint w = uint(imageSize(target).x);
  imageStore(target, ivec2(int(i % w), int(i / w)), vec4(float(i), float(k_scale), 0.0f, 1.0f));
}
