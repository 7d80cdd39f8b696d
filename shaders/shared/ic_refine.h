// ic_refine.h: adaptive stratified super-sampling of a record's gather (issue #15,
// --ic-record-error, --ic-record-budget), the same code in the record kernel (cache_sample.glsl)
// and the CPU reference (src/ic/cpu_cache.cpp).
//
// After the pilot pass (one sample per stratum), super-samples go where they lower the record's
// error most. With E = pi/(MN) sum_j Y_j, the relative variance is sum_j sigma_j^2 / n_j over
// (sum_j Y_j)^2, and the fewest samples that reach a target e are Neyman's allocation
// n_j = lambda sigma_j, lambda = (sum_j sigma_j) / (e sum_j Y_j)^2. lambda is capped so that the
// samples stay within the budget, record_budget M N in all, and each lane within its own share of
// it (lavapipe's loop cap, docs/architecture.md, and the lanes' balance).
//
// sigma_j comes from the pilots of the stratum's neighbours (ic_stratum_pilot), not from its own,
// and the stratum's value is the mean of its pilot and its super-samples. A count chosen from the
// stratum's own pilot would bias it: first written so (the pilot against its partner's), a pilot
// that agreed with its partner was kept, one that did not was replaced, and the test cone's
// irradiance came out 3 % low. Here a stratum's pilot enters its count only
// through lambda, one of M N terms. The record's stated error (rel_error) counts a super-sampled
// stratum's own sample variance over its n_j, and ic_pilot_noise's estimate for the others.
// Its direction (rotational gradient, coefficients) and hit distance (harmonic mean, walls,
// horizon) stay the pilot's.
//
// The includer defines the strata's accessors: ic_stratum(j, k), ic_set_stratum(j, k, v), and
// ic_refine_sample(j, k, c), super-sample c >= 1 of stratum (j, k) (the kernel's is
// ic_gather_sample at the record's site; a CPU test's may be any radiance function).
#ifndef ICVK_SHARED_IC_REFINE_H
#define ICVK_SHARED_IC_REFINE_H
#include "prelude.h"
#include "ic_gather.h"
#include "ic_gradients.h"

ICVK_BEGIN

// The most samples one stratum takes, its pilot included (a count fits in a byte).
const uint k_ic_refine_max_samples = 64u;

// (sigma_j, Y_j): sigma_j from the pilots of the stratum's eight neighbours (the sample
// deviation of their luminance; rings j - 1 .. j + 1, sectors k - 1 .. k + 1, wrapping in k), Y_j
// its own pilot. (0, 0) for a stratum with no sample; sigma 0 with fewer than two neighbours.
// It counts the contrast of an edge as well as noise: both are where super-samples pay.
INLINE vec2 ic_stratum_pilot(uint j, uint k, uint m, uint n) {
  vec4 c = ic_stratum(j, k);
  if (c.w == k_ic_no_sample) return vec2(0.0f);
  float y = ic_luminance(vec3(c.x, c.y, c.z));
  vec3 acc = vec3(0.0f);  // count, sum, sum of squares
  for (uint d = 0u; d < 9u; ++d) {
    uint dj = d / 3u;
    uint dk = d - 3u * dj;
    bool inside = d != 4u && (j + dj >= 1u) && (j + dj <= m);
    uint jj = inside ? j + dj - 1u : j;
    uint kk = (k + n + dk - 1u) % n;
    vec4 o = ic_stratum(jj, kk);
    if (inside && o.w != k_ic_no_sample) {
      float yo = ic_luminance(vec3(o.x, o.y, o.z));
      acc += vec3(1.0f, yo, yo * yo);
    }
  }
  if (acc.x < 2.0f) return vec2(0.0f, y);
  float variance = max(acc.z - acc.y * acc.y / acc.x, 0.0f) / (acc.x - 1.0f);
  return vec2(sqrt(variance), y);
}

// Neyman's lambda for the record's pilot sums (sum sigma, sum Y), within the budget; 0: no
// super-samples (refinement off, a black or noiseless record).
INLINE float ic_refine_lambda(vec2 pilot, float target, float budget, uint strata) {
  if (target <= 0.0f || budget <= 1.0f || pilot.x <= 0.0f || pilot.y <= 0.0f) return 0.0f;
  float ty = target * pilot.y;
  float lambda = pilot.x / (ty * ty);
  return min(lambda, budget * float(strata) / pilot.x);
}

// The super-samples a stratum takes beyond its pilot: round(lambda sigma) - 1, or 0 below two.
INLINE uint ic_refine_extra(float sigma, float lambda) {
  float c = min(lambda * sigma, float(k_ic_refine_max_samples));
  uint n = uint(c + 0.5f);
  return n >= 2u ? n - 1u : 0u;
}

// A lane's lambda within its share of the budget: (budget - 1) super-samples for each of its
// sampled strata, against the `demand` its strata make at lambda.
INLINE float ic_lane_lambda(float lambda, uint demand, uint lane_strata, float budget) {
  float share = (budget - 1.0f) * float(lane_strata);
  return float(demand) > share ? lambda * share / float(demand) : lambda;
}

// Super-samples stratum (j, k) `extra` times: its value becomes the mean of the pilot and the
// super-samples (ic_set_stratum), its noise the samples' unbiased variance over their count.
INLINE void ic_refine_stratum(INOUT(IcSums) s, uint j, uint k, uint extra) {
  vec4 pilot = ic_stratum(j, k);
  vec3 sum = vec3(pilot.x, pilot.y, pilot.z);
  float y0 = ic_luminance(sum);
  float y1 = y0;
  float y2 = y0 * y0;
  for (uint c = 1u; c <= extra; ++c) {
    IcGatherSample gs = ic_refine_sample(j, k, c);
    sum += gs.radiance;
    float y = ic_luminance(gs.radiance);
    y1 += y;
    y2 += y * y;
    s.rays += gs.rays;
  }
  float count = float(extra + 1u);
  float mean_y = y1 / count;
  float variance = max(y2 / count - mean_y * mean_y, 0.0f) * count / (count - 1.0f);
  s.noise += vec2(variance / count, mean_y);
  s.extra += extra;
  s.supersampled += 1u;
  ic_set_stratum(j, k, vec4(sum / count, pilot.w));
}

ICVK_END
#endif
