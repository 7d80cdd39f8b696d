// ic_gradients.h: a record's irradiance and its Ward-Heckbert gradients from a stratified
// cosine-weighted hemisphere, the same code in the record kernel (cache_sample.comp) and on the
// CPU (src/ic/cpu_cache.cpp, tests).
//
// Strata: M rings in elevation (sin^2 theta_j- = j / M) by N sectors in azimuth (phi_k- = 2 pi k/N),
// each of projected solid angle pi / (MN) (sampling.h). With L_jk the radiance and R_jk the hit
// distance of cell (j, k), REFERENCE.md a.2:
//   E       = pi/(MN) sum_jk L_jk                                                   (W&H eq. 7)
//   grad_r  = pi/(MN) sum_jk L_jk tan theta_jk u(phi_jk + pi/2)  [= int L (n x w) dw]  (W&H eq. 9)
//   grad_t  = sum_k [ u_k (2 pi/N) sum_{j>=1} sin theta_j- cos^2 theta_j- (L_jk - L_j-1,k) / min(R_jk, R_j-1,k)
//                   + v_k- sum_j (sin theta_j+ - sin theta_j-) (L_jk - L_j,k-1) / min(R_jk, R_j,k-1) ]
//                                                                                    (W&H eq. 11)
// u_k is the tangent at the sector's centre azimuth, v_k- the normal of the wall between sectors
// k-1 and k (k-1 wraps to N-1: the first sector has a wall on both sides). The ring sum starts at
// j = 1 (Mitsuba's `j > 1` drops the first wall) and the rotational sign follows n x w (the
// rtx-pathtracer sign is flipped); tests/core/ic_gradient_test.cpp checks both against Lambert's
// polygon formula. The min of the two distances is what makes the gradient occlusion-aware: a
// wall between cells moves with the nearer surface.
//
// The includer defines vec4 ic_stratum(uint j, uint k): xyz the radiance, w the hit distance of
// cell (j, k), and the per-sample terms run first for every stratum, the wall terms after.
#ifndef ICVK_SHARED_IC_GRADIENTS_H
#define ICVK_SHARED_IC_GRADIENTS_H
#include "prelude.h"
#include "frame.h"
#include "ic_common.h"
#include "ic_horizon.h"
#include "ray.h"
#include "sampling.h"
#include "trig.h"
#include "types.h"

ICVK_BEGIN

// Running sums over strata, in the record's local frame (z along its normal). The irradiance and
// rotational sums still lack the pi/(MN) factor; ic_finish_record applies it.
struct IcSums {
  vec3 irradiance;
  float inv_distance;  // sum of 1 / R_jk (harmonic mean)
  vec3 rot_r;
  float min_distance;  // over strata above k_ic_min_distance_cos
  vec3 rot_g;
  uint rays;
  vec3 rot_b;
  uint samples;  // strata that held a sample (not below the geometric surface)
  vec3 trans_r;
  vec3 trans_g;
  vec3 trans_b;
  IcHorizon horizon;  // the nearest hits per sector, low rays and overhead (ic_horizon.h)
  vec2 noise;         // (sum of the strata's variance estimates, sum of their luminance): ic_add_noise
  uint extra;         // super-samples traced (ic_refine.h), beyond one per stratum
  uint supersampled;  // strata whose value is the mean of super-samples
};

INLINE IcSums ic_empty_sums() {
  IcSums s;
  s.irradiance = vec3(0.0f);
  s.inv_distance = 0.0f;
  s.rot_r = vec3(0.0f);
  s.min_distance = k_ray_far;
  s.rot_g = vec3(0.0f);
  s.rays = 0u;
  s.rot_b = vec3(0.0f);
  s.samples = 0u;
  s.trans_r = vec3(0.0f);
  s.trans_g = vec3(0.0f);
  s.trans_b = vec3(0.0f);
  s.horizon = ic_horizon_empty();
  s.noise = vec2(0.0f);
  s.extra = 0u;
  s.supersampled = 0u;
  return s;
}

INLINE void ic_merge_sums(INOUT(IcSums) a, IcSums b) {
  a.irradiance += b.irradiance;
  a.inv_distance += b.inv_distance;
  a.rot_r += b.rot_r;
  a.rot_g += b.rot_g;
  a.rot_b += b.rot_b;
  a.trans_r += b.trans_r;
  a.trans_g += b.trans_g;
  a.trans_b += b.trans_b;
  a.min_distance = min(a.min_distance, b.min_distance);
  a.rays += b.rays;
  a.samples += b.samples;
  ic_horizon_merge(a.horizon, b.horizon);
  a.noise += b.noise;
  a.extra += b.extra;
  a.supersampled += b.supersampled;
}

// Adds radiance `l` arriving from local direction `d` (z > 0) whose ray hit at `distance`
// (k_ray_far: escaped; k_ic_no_sample: none): the irradiance, the rotational gradient and the
// distance terms.
INLINE void ic_add_sample(INOUT(IcSums) s, vec3 d, vec3 l, float distance, float min_cos) {
  if (distance == k_ic_no_sample) return;
  s.samples += 1u;
  s.irradiance += l;
  // n x w = (-y, x, 0), divided by the density's cos theta: tan theta u(phi + pi/2).
  vec3 rot = vec3(-d.y, d.x, 0.0f) / max(d.z, min_cos);
  s.rot_r += l.x * rot;
  s.rot_g += l.y * rot;
  s.rot_b += l.z * rot;
  s.inv_distance += 1.0f / max(distance, 1e-30f);
  if (d.z > k_ic_min_distance_cos) s.min_distance = min(s.min_distance, distance);
  ic_horizon_add(s.horizon, d, distance);
}

INLINE void ic_add_trans(INOUT(IcSums) s, vec3 dl, vec3 dir) {
  s.trans_r += dl.x * dir;
  s.trans_g += dl.y * dir;
  s.trans_b += dl.z * dir;
}

// Adds the translational-gradient terms of the walls below (ring j-1) and left (sector k-1) of
// cell (j, k) of an m x n stratification.
INLINE void ic_add_walls(INOUT(IcSums) s, uint j, uint k, uint m, uint n) {
  vec4 c = ic_stratum(j, k);
  if (c.w == k_ic_no_sample) return;
  vec3 lc = vec3(c.x, c.y, c.z);
  float sin_lo = sqrt(float(j) / float(m));
  float sin_hi = sqrt(float(j + 1u) / float(m));
  vec4 below = j > 0u ? ic_stratum(j - 1u, k) : c;
  if (j > 0u && below.w != k_ic_no_sample) {
    float cos2_lo = float(m - j) / float(m);
    vec2 u = cos_sin_turns((float(k) + 0.5f) / float(n));
    float w = (k_two_pi / float(n)) * sin_lo * cos2_lo / max(min(c.w, below.w), 1e-30f);
    ic_add_trans(s, (lc - vec3(below.x, below.y, below.z)) * w, vec3(u.x, u.y, 0.0f));
  }
  vec4 left = ic_stratum(j, k == 0u ? n - 1u : k - 1u);
  if (left.w == k_ic_no_sample) return;
  vec2 v = cos_sin_turns(float(k) / float(n));
  float w = (sin_hi - sin_lo) / max(min(c.w, left.w), 1e-30f);
  ic_add_trans(s, (lc - vec3(left.x, left.y, left.z)) * w, vec3(-v.y, v.x, 0.0f));
}

// The record's noise: each stratum's variance is estimated from the difference to its partner in
// the same ring (sectors 2q and 2q + 1; the last of an odd ring pairs with the one before),
// sigma^2 ~ (Y_a - Y_b)^2 / 2 in luminance, the standard estimator for one sample per stratum
// (it also counts the true change between the two cells, so it errs high). With E = pi/(MN) sum Y,
// the relative standard error is sqrt(sum sigma^2) / sum Y (ic_finish_record). A stratum or
// partner with no sample adds nothing.
//
// ic_pilot_noise is one stratum's part: (sigma^2, Y, 1), or (0, 0, 0) for a stratum with no sample.
INLINE vec3 ic_pilot_noise(uint j, uint k, uint n) {
  vec4 c = ic_stratum(j, k);
  if (c.w == k_ic_no_sample) return vec3(0.0f);
  uint partner = (k & 1u) == 0u ? (k + 1u < n ? k + 1u : (k > 0u ? k - 1u : k)) : k - 1u;
  vec4 o = ic_stratum(j, partner);
  float y = ic_luminance(vec3(c.x, c.y, c.z));
  if (o.w == k_ic_no_sample || partner == k) return vec3(0.0f, y, 1.0f);
  float d = y - ic_luminance(vec3(o.x, o.y, o.z));
  return vec3(0.5f * d * d, y, 1.0f);
}

INLINE void ic_add_noise(INOUT(IcSums) s, uint j, uint k, uint n) {
  vec3 p = ic_pilot_noise(j, k, n);
  s.noise += vec2(p.x, p.y);
}

// The width of one pixel on the surface at a record: the primary ray cone's width `cone` over
// sqrt(cos) of the angle between the surface and the view ray, the square root of the pixel's
// projected area (Mitsuba's 2 sqrt(A_px), pbrt-v2's sqrt|dpdx x dpdy|). The plain cone width would
// let footprints on grazing surfaces shrink to a pixel along the foreshortened axis. cos is
// floored at 0.01 (at most 10x the cone width).
INLINE float ic_pixel_width(float cone, vec3 view_dir, vec3 ng) {
  return cone / sqrt(max(abs(dot(view_dir, ng)), 0.01f));
}

// Where the radius fix-ups leave R_i (REFERENCE.md a.3): the gradient limit, then the clamps.
struct IcRadius {
  float unclamped;
  float lo;
  float hi;
  float value;
  uint flags;
};

INLINE float ic_max_length(vec3 a, vec3 b, vec3 c) { return max(length(a), max(length(b), length(c))); }

// The record's radius bounds: world-space limits, and the screen-space limits of its footprint
// a R_i in pixels of width pixel_width (ic_pixel_width: the primary ray cone there, projected on
// the surface). A maximum below the minimum wins: the footprint never exceeds max_px.
INLINE IcRadius ic_radius_bounds(float unclamped, float pixel_width, IcPush p) {
  IcRadius r;
  r.unclamped = unclamped;
  r.lo = 0.0f;
  r.hi = k_ray_far;
  if ((p.flags & k_ic_world_clamp) != 0u) {
    r.lo = p.world_min_radius;
    r.hi = p.world_max_radius;
  }
  if ((p.flags & k_ic_screen_clamp) != 0u && pixel_width > 0.0f) {
    r.lo = max(r.lo, p.min_px * pixel_width / p.accuracy);
    r.hi = min(r.hi, p.max_px * pixel_width / p.accuracy);
  }
  r.lo = max(min(r.lo, r.hi), k_ic_min_radius);
  r.hi = max(r.hi, r.lo);
  r.value = clamp(unclamped, r.lo, r.hi);
  r.flags = 0u;
  if (unclamped < r.lo) r.flags |= k_ic_record_min_clamped;
  if (unclamped > r.hi) r.flags |= k_ic_record_max_clamped;
  return r;
}

// Scales the per-channel translational gradient g of irradiance e so that its change over the
// footprint, a R |g|, is at most e (Radiance ambcomp.c caps the same first-order change).
INLINE vec3 ic_cap_gradient(vec3 g, float e, float footprint, INOUT(uint) flags) {
  float change = length(g) * footprint;
  if (change > e) {
    flags |= k_ic_record_gradient_capped;
    return change > 0.0f ? g * (e / change) : g;
  }
  return g;
}

// The record from its sums: irradiance, gradients in world space (frame t, b, normal), distances,
// and the radius after the gradient limit and the clamps of p.flags. Neighbour clamping comes later,
// on the host, once the record's neighbours exist.
INLINE IcRecord ic_finish_record(IcSums s, uint m, uint n, vec3 position, vec3 normal, vec3 t, vec3 b,
                                 float pixel_width, uint site, IcPush p) {
  float scale = k_pi / float(m * n);
  IcRecord r;
  r.position = position;
  r.normal = normal;
  r.irradiance = s.irradiance * scale;
  r.rot_grad_r = frame_to_world(s.rot_r * scale, t, b, normal);
  r.rot_grad_g = frame_to_world(s.rot_g * scale, t, b, normal);
  r.rot_grad_b = frame_to_world(s.rot_b * scale, t, b, normal);
  r.trans_grad_r = frame_to_world(s.trans_r, t, b, normal);
  r.trans_grad_g = frame_to_world(s.trans_g, t, b, normal);
  r.trans_grad_b = frame_to_world(s.trans_b, t, b, normal);
  // Over the strata that held a sample: those below the geometric surface say nothing of distance.
  r.harmonic_distance = s.inv_distance > 0.0f ? float(s.samples) / s.inv_distance : k_ray_far;
  r.min_distance = s.min_distance;
  r.pixel_width = pixel_width;
  r.site = site;
  uint flags = p.level & k_ic_level_mask;

  float radius = min(r.harmonic_distance, k_ray_far);
  if ((p.flags & k_ic_gradient_limit) != 0u) {
    // R_i <= E_i / |grad_t E_i| for every channel with light.
    vec3 e = r.irradiance;
    vec3 g = vec3(length(r.trans_grad_r), length(r.trans_grad_g), length(r.trans_grad_b));
    float limit = k_ray_far;
    if (g.x > 0.0f && e.x > 0.0f) limit = min(limit, e.x / g.x);
    if (g.y > 0.0f && e.y > 0.0f) limit = min(limit, e.y / g.y);
    if (g.z > 0.0f && e.z > 0.0f) limit = min(limit, e.z / g.z);
    if (limit < radius) {
      radius = limit;
      flags |= k_ic_record_gradient_limited;
    }
  }
  IcRadius rr = ic_radius_bounds(radius, pixel_width, p);
  r.radius = rr.value;
  r.radius_unclamped = rr.unclamped;
  // A circle: both semi-axes R_i, no Hessian.
  r.axis_u = t;
  r.radius_v = rr.value;
  r.radius_v_unclamped = rr.unclamped;
  r.hess_r = vec3(0.0f);
  r.hess_g = vec3(0.0f);
  r.hess_b = vec3(0.0f);
  r.lambda_u = 0.0f;
  r.lambda_v = 0.0f;
  r.radius_min = rr.lo;
  r.radius_max = rr.hi;
  flags |= rr.flags;
  if ((p.flags & k_ic_gradient_cap) != 0u) {
    float footprint = p.accuracy * r.radius;
    r.trans_grad_r = ic_cap_gradient(r.trans_grad_r, r.irradiance.x, footprint, flags);
    r.trans_grad_g = ic_cap_gradient(r.trans_grad_g, r.irradiance.y, footprint, flags);
    r.trans_grad_b = ic_cap_gradient(r.trans_grad_b, r.irradiance.z, footprint, flags);
  }
  r.level_flags = flags;
  r.horizon = ic_horizon_pack_pair(s.horizon.lo, s.horizon.hi, r.harmonic_distance);
  r.overhead = ic_horizon_pack_pair(s.horizon.up_lo, s.horizon.up_hi, r.harmonic_distance);
  r.rel_error = s.noise.y > 0.0f ? sqrt(s.noise.x) / s.noise.y : 0.0f;
  r.samples = s.samples + s.extra;
  r.rays = s.rays;
  r.supersampled = s.supersampled;
  return r;
}

ICVK_END
#endif
