// sampling.h: cosine-weighted hemisphere sampling, stratified in the M (elevation) x N
// (azimuth) cells of Ward & Heckbert 1992, which the irradiance-gradient formulas index.
//
// Cell (j, k) with jitter (u, v) in [0,1)^2 maps to
//   sin^2 θ = (j + u) / M,   φ = 2π (k + v) / N,
// so each cell has equal projected solid angle 1/(MN) and the density is p(ω) = cos θ / π
// (Ward & Heckbert, "Irradiance Gradients", EGWR 1992, §3). Directions are in the local frame,
// z along the normal.
#ifndef ICVK_SHARED_SAMPLING_H
#define ICVK_SHARED_SAMPLING_H
#include "prelude.h"
#include "trig.h"

ICVK_BEGIN

// Density of cosine-weighted directions, per unit solid angle.
INLINE float cosine_hemisphere_pdf(float cos_theta) {
  return cos_theta > 0.0f ? cos_theta * k_inv_pi : 0.0f;
}

// Direction in stratum (j, k) of an M x N stratification; xi is the jitter inside the cell.
// cos^2 θ = (M - j - u) / M is formed as ((M - 1 - j) + (1 - u)) / M, exact in its numerator, so
// the top stratum never rounds onto the horizon: z > 0 and the pdf > 0 for every u < 1.
INLINE vec3 sample_cosine_stratum(uint j, uint k, uint m, uint n, vec2 xi) {
  float cos2 = (float(m - 1u - j) + (1.0f - xi.x)) / float(m);
  float sin_theta = sqrt(max(0.0f, 1.0f - cos2));
  float cos_theta = sqrt(cos2);
  vec2 cs = cos_sin_turns((float(k) + xi.y) / float(n));
  return vec3(cs.x * sin_theta, cs.y * sin_theta, cos_theta);
}

// Unstratified cosine-weighted direction from a uniform point of [0,1)^2.
INLINE vec3 sample_cosine_hemisphere(vec2 u) {
  return sample_cosine_stratum(0u, 0u, 1u, 1u, u);
}

ICVK_END
#endif
