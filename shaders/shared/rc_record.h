// rc_record.h: one coefficient of a radiance record and its gradients, from the same stratified
// cosine-weighted gather as an irradiance record (ic_gradients.h; docs/radiance-cache.md). The
// same code in the record kernel and on the CPU (tests/core/rc_record_test.cpp).
//
// A record stores, per colour channel and per hemispherical harmonic H_l^m (hsh.h) of its frame,
// the cosine-weighted incident radiance and its first derivatives:
//   mu       = integral of L cos H                     ~ pi/(MN) sum_jk L_jk H(w_jk)
//   trans    = d mu / dx, dy (x, y: the record's tangent and bitangent): Ward & Heckbert's wall
//              terms (ic_gradients.h, W&H eq. 11) each weighted by H at its wall's middle, since a
//              wall that moves trades solid angle between its two cells there; occlusion-aware by
//              the same min of the two cells' distances (Krivanek et al. SCCG 2005 weight the wall
//              terms by the basis functions the same way);
//   rot      = d mu / d(normal tilted towards x, y), the frame held: only the cosine changes, so
//              rot = integral of L w_x H (resp. w_y) ~ pi/(MN) sum L w_x H / cos, with cos clamped
//              as the irradiance record's rotational gradient is (ic_rotation_min_cos).
// For H_0^0 = 1 / sqrt(2 pi) these are the irradiance record's E and translational gradient over
// sqrt(2 pi), and its rotational gradient rearranged (tests/core/rc_record_test.cpp feeds the same
// strata to both).
//
// The includer defines ic_stratum(j, k) (radiance, distance) and ic_stratum_dir(j, k) (the local
// direction of cell (j, k)'s sample), as for ic_gradients.h.
#ifndef ICVK_SHARED_RC_RECORD_H
#define ICVK_SHARED_RC_RECORD_H
#include "prelude.h"
#include "hsh.h"
#include "ic_common.h"
#include "rc_layout.h"
#include "trig.h"

ICVK_BEGIN

// Coefficient (l, m) of an M x N stratification's record.
INLINE RcCoefficient rc_coefficient(int l, int m, uint rings, uint sectors, float min_cos) {
  RcCoefficient c;
  c.mu = vec3(0.0f);
  c.trans_x = vec3(0.0f);
  c.trans_y = vec3(0.0f);
  c.rot_x = vec3(0.0f);
  c.rot_y = vec3(0.0f);
  for (uint j = 0u; j < rings; ++j) {
    float sin_lo = sqrt(float(j) / float(rings));
    float sin_hi = sqrt(float(j + 1u) / float(rings));
    float cos_lo = sqrt(float(rings - j) / float(rings));
    float sin_mid = sqrt((float(j) + 0.5f) / float(rings));
    float cos_mid = sqrt(max(0.0f, 1.0f - sin_mid * sin_mid));
    for (uint k = 0u; k < sectors; ++k) {
      vec4 s = ic_stratum(j, k);
      if (s.w == k_ic_no_sample) continue;
      vec3 ls = vec3(s.x, s.y, s.z);
      vec3 d = ic_stratum_dir(j, k);
      float h = hsh_basis(l, m, d);
      c.mu += ls * h;
      float inv_cos = 1.0f / max(d.z, min_cos);
      c.rot_x += ls * (h * d.x * inv_cos);
      c.rot_y += ls * (h * d.y * inv_cos);
      // The wall below (between rings j - 1 and j), at the sector's middle azimuth.
      if (j > 0u) {
        vec4 below = ic_stratum(j - 1u, k);
        if (below.w != k_ic_no_sample) {
          vec2 u = cos_sin_turns((float(k) + 0.5f) / float(sectors));
          float hw = hsh_basis(l, m, vec3(sin_lo * u.x, sin_lo * u.y, cos_lo));
          float w = (k_two_pi / float(sectors)) * sin_lo * cos_lo * cos_lo / max(min(s.w, below.w), 1e-30f) * hw;
          vec3 dl = (ls - vec3(below.x, below.y, below.z)) * w;
          c.trans_x += dl * u.x;
          c.trans_y += dl * u.y;
        }
      }
      // The wall on the left (between sectors k - 1 and k), at the ring's middle elevation.
      vec4 left = ic_stratum(j, k == 0u ? sectors - 1u : k - 1u);
      if (left.w != k_ic_no_sample) {
        vec2 v = cos_sin_turns(float(k) / float(sectors));
        float hw = hsh_basis(l, m, vec3(sin_mid * v.x, sin_mid * v.y, cos_mid));
        float w = (sin_hi - sin_lo) / max(min(s.w, left.w), 1e-30f) * hw;
        vec3 dl = (ls - vec3(left.x, left.y, left.z)) * w;
        c.trans_x += dl * (-v.y);
        c.trans_y += dl * v.x;
      }
    }
  }
  float scale = k_pi / float(rings * sectors);
  c.mu *= scale;
  c.rot_x *= scale;
  c.rot_y *= scale;
  return c;
}

// Coefficient `index` (hsh_index order) of the record: what the record kernel's lane `index`
// computes (cache_sample.glsl) and its CPU twin (src/ic/cpu_cache.cpp).
INLINE RcCoefficient rc_coefficient_at(uint index, uint rings, uint sectors) {
  int l = hsh_band(index);
  return rc_coefficient(l, int(index) - l * (l + 1), rings, sectors, ic_rotation_min_cos(rings));
}

// Part p of a coefficient in the order the coefficient buffer packs them (rc_layout.h
// k_rc_coefficient_floats): 0 mu, 1 trans_x, 2 trans_y, 3 rot_x, 4 rot_y.
INLINE vec3 rc_coefficient_part(RcCoefficient k, uint p) {
  if (p == 0u) return k.mu;
  if (p == 1u) return k.trans_x;
  if (p == 2u) return k.trans_y;
  if (p == 3u) return k.rot_x;
  return k.rot_y;
}

ICVK_END
#endif
