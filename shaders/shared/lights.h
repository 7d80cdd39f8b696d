// lights.h: sampling emissive triangles (chosen by power with an alias table) and the uniform sky,
// and the densities multiple importance sampling needs.
#ifndef ICVK_SHARED_LIGHTS_H
#define ICVK_SHARED_LIGHTS_H
#include "prelude.h"
#include "types.h"

ICVK_BEGIN

// A point uniformly distributed on the triangle (v0, v0 + e1, v0 + e2): the square-root map
// (Shirley and Chiu; pbrt-v3 UniformSampleTriangle).
INLINE vec3 sample_triangle(vec3 v0, vec3 e1, vec3 e2, vec2 u) {
  float s = sqrt(u.x);
  float b1 = 1.0f - s;
  float b2 = u.y * s;
  return v0 + b1 * e1 + b2 * e2;
}

// Solid-angle density of reaching a light point at `dist2` squared distance whose normal makes
// cosine `cos_light` with the direction back to the shading point: pdf_area * d^2 / cos.
INLINE float light_solid_angle_pdf(float select_pdf, float area, float dist2, float cos_light) {
  return cos_light > 0.0f ? select_pdf * dist2 / (area * cos_light) : 0.0f;
}

// The power heuristic with beta = 2 (Veach 1997, sec. 9.2.4), for one sample of each strategy.
// Written as 1 / (1 + (b / a)^2) so that huge densities (a tiny light seen edge-on) give 1, not
// inf / inf.
INLINE float power_heuristic(float pdf_a, float pdf_b) {
  if (!(pdf_a > 0.0f)) return 0.0f;
  float ratio = pdf_b / pdf_a;
  return 1.0f / (1.0f + ratio * ratio);
}

// The sky is sampled uniformly over the hemisphere about the surface normal.
const float k_sky_sample_pdf = 0.15915494309189535f;  // 1 / (2 pi)

INLINE float luminance(vec3 c) { return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z; }

ICVK_END
#endif
