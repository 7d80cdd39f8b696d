#version 460
// Hemisphere samples as the record kernels will draw them. params.param0 x params.param1 = M x N
// strata; item i is stratum i mod MN of set i / MN, jittered by rng_2d(set, stratum, 0, seed).
// With params.fparams.x > 0 the samples are unstratified: sample_cosine_hemisphere(rng_2d(i, 0, 0, seed)).
#include "unit_dispatch.glsl"
#include "shared/rng.h"
#include "shared/sampling.h"

layout(std430, binding = ICVK_BINDING_TEST_INPUT) readonly buffer Unused { uint unused[]; };
layout(std430, binding = ICVK_BINDING_TEST_OUTPUT) writeonly buffer Out { DirectionSample samples[]; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= params.count) return;
  vec3 d;
  if (params.fparams.x > 0.0f) {
    d = sample_cosine_hemisphere(rng_2d(i, 0u, 0u, params.seed));
  } else {
    uint m = params.param0, n = params.param1;
    uint stratum = i % (m * n), set = i / (m * n);
    d = sample_cosine_stratum(stratum / n, stratum % n, m, n, rng_2d(set, stratum, 0u, params.seed));
  }
  samples[i].direction_pdf = vec4(d, cosine_hemisphere_pdf(d.z));
}
