// ic_interpolate.h: weights, gradient extrapolation and the per-pixel sum of the splat pass
// (cache_splat.comp), and the same on the CPU (src/ic/cpu_cache.cpp). REFERENCE.md a.1, a.2, a.5.
//
// The includer defines
//   IcRecord ic_record(uint i);        // record i
//   uint ic_tile_entry(uint i);         // record indices of every tile, tile after tile
//   uvec2 ic_tile_range(uint tile);     // [begin, end) of a tile's entries
#ifndef ICVK_SHARED_IC_INTERPOLATE_H
#define ICVK_SHARED_IC_INTERPOLATE_H
#include "prelude.h"
#include "ic_common.h"
#include "ic_horizon.h"
#include "ray.h"
#include "types.h"

ICVK_BEGIN

// Hessian records: the ellipse distance e = |((d.u)/R_u, (d.v)/R_v, (d.n_i)/R_u)| (Radiance's
// ellipse test, the normal offset measured on the minor radius) and Radiance's tent product
// w = (1 - e/a)(1 - sqrt(1 - n.n_i) / sqrt(1 - cos_normal_limit)); the host sets a = 1 for this
// metric, so the footprint is the ellipse of the Hessian radii.
INLINE float ic_hessian_weight(IcRecord r, vec3 d, float normal_term, IcPush p) {
  vec3 v = cross(r.normal, r.axis_u);
  vec3 q = vec3(dot(d, r.axis_u) / r.radius, dot(d, v) / r.radius_v, dot(d, r.normal) / r.radius);
  float e = length(q) / p.accuracy;
  float normal_reach = sqrt(max(1e-12f, 1.0f - p.cos_normal_limit));
  return max(0.0f, 1.0f - e) * max(0.0f, 1.0f - normal_term / normal_reach);
}

// The behind test's tolerance (ic_common.h k_ic_behind_tolerance): rounding-sized.
INLINE float ic_behind_tolerance(IcRecord r, float accuracy) {
  float t = k_ic_behind_tolerance * accuracy * r.radius;
  return r.pixel_width > 0.0f ? min(t, k_ic_behind_pixels * r.pixel_width) : t;
}

// The weight of record r at point x with unit normal n (0: the record does not apply).
//   Ward:  eps = |x - x_i| / R_i + sqrt(1 - n.n_i),  w = a / eps - 1  (the K&G form 1/eps - 1/a,
//          times a: it reaches 0 at the validity boundary eps = a and 1 at eps = a/2).
//   T&L:   w = 1 - kappa max(eps_p, eps_n) with eps_p = |x - x_i| / (R_i / 2) and
//          eps_n = sqrt(1 - n.n_i) / sqrt(1 - cos 10 deg), as Mitsuba codes it (REFERENCE.md a.5),
//          with kappa = 1 / (2a): both metrics then reach a R_i, and `a` is the one quality knob
//          (a = 0.5 is Mitsuba's kappa = 1 and its 10 degrees).
// The behind test, the normal limit and leak control (ic_horizon.h) come first when switched on.
INLINE float ic_weight(IcRecord r, vec3 x, vec3 n, IcPush p) {
  vec3 d = x - r.position;
  float dist = length(d);
  float ndot = dot(n, r.normal);
  if ((p.flags & k_ic_normal_limit) != 0u && ndot < p.cos_normal_limit) return 0.0f;
  if ((p.flags & k_ic_behind_test) != 0u &&
      0.5f * dot(d, n + r.normal) < -ic_behind_tolerance(r, p.accuracy))
    return 0.0f;
  if ((p.flags & k_ic_leak_control) != 0u && ic_horizon_blocks(r.horizon, r.overhead, r.normal, r.harmonic_distance, d)) return 0.0f;
  float normal_term = sqrt(max(0.0f, 1.0f - ndot));
  if (p.metric == k_ic_metric_hessian) return ic_hessian_weight(r, d, normal_term, p);
  if (p.metric == k_ic_metric_tl) {
    float eps = max(dist / (p.accuracy * r.radius), normal_term / (2.0f * p.accuracy * k_ic_tl_normal_scale));
    return max(0.0f, 1.0f - eps);
  }
  // Weights stay finite at the record itself: at most 10^6.
  float eps = max(dist / r.radius + normal_term, p.accuracy * 1e-6f);
  return max(0.0f, p.accuracy / eps - 1.0f);
}

// E_i + (n_i x n).grad_r + (x - x_i).grad_t per channel (Ward & Heckbert 1992, eq. 12), with
// k_ic_second_order also + (1/2) D^T H D for D the offset in the record's axes (Jarosz et al.
// 2012), that term kept within +-E_i / 2 so that a noisy Hessian cannot swing the value further
// than the footprint's own error budget allows; the sum kept within [0.05, 20] E_i.
INLINE float ic_second_order_term(vec3 h, float du, float dv, float e) {
  float s = 0.5f * (h.x * du * du + 2.0f * h.y * du * dv + h.z * dv * dv);
  return clamp(s, -0.5f * e, 0.5f * e);
}

INLINE vec3 ic_extrapolate(IcRecord r, vec3 x, vec3 n, uint flags) {
  vec3 e = r.irradiance;
  if ((flags & k_ic_gradients) == 0u) return e;
  vec3 axis = cross(r.normal, n);
  vec3 d = x - r.position;
  vec3 delta = vec3(dot(axis, r.rot_grad_r) + dot(d, r.trans_grad_r), dot(axis, r.rot_grad_g) + dot(d, r.trans_grad_g),
                    dot(axis, r.rot_grad_b) + dot(d, r.trans_grad_b));
  if ((flags & k_ic_second_order) != 0u) {
    float du = dot(d, r.axis_u);
    float dv = dot(d, cross(r.normal, r.axis_u));
    delta += vec3(ic_second_order_term(r.hess_r, du, dv, e.x), ic_second_order_term(r.hess_g, du, dv, e.y),
                  ic_second_order_term(r.hess_b, du, dv, e.z));
  }
  return clamp(e + delta, e * k_ic_extrapolation_min, e * k_ic_extrapolation_max);
}

// The interpolation at one surface point: xyz sum w_i E_i(x, n), w sum w_i over the records of
// `tile`, in their stored order (so the float sums are the same on every run). With with_value
// false only the weights are summed (the coverage pass).
const uint k_ic_no_record = 0xffffffffu;

INLINE vec4 ic_interpolate(vec3 x, vec3 n, uint tile, IcPush p, bool with_value) {
  uvec2 range = ic_tile_range(tile);
  vec3 sum = vec3(0.0f);
  float weights = 0.0f;
  for (uint e = range.x; e < range.y; ++e) {
    IcRecord r = ic_record(ic_tile_entry(e));
    float w = ic_weight(r, x, n, p);
    if (with_value && w > 0.0f) sum += w * ic_extrapolate(r, x, n, p.flags);
    weights += w;
  }
  return vec4(sum, weights);
}

// The fallback of a point no record of `tile` has weight at: the record closest in
// |x - x_i| / R_i + (1 - n.n_i) among those facing its way (n.n_i > 0), or k_ic_no_record. A loop
// of its own, run only where the weights sum to 0, so the interpolation pays nothing for it.
INLINE uint ic_nearest_record(vec3 x, vec3 n, uint tile) {
  uvec2 range = ic_tile_range(tile);
  float best = k_ray_far;
  uint nearest = k_ic_no_record;
  for (uint e = range.x; e < range.y; ++e) {
    uint i = ic_tile_entry(e);
    IcRecord r = ic_record(i);
    float rel = length(x - r.position) / r.radius + (1.0f - dot(n, r.normal));
    if (rel < best && dot(n, r.normal) > 0.0f) {
      best = rel;
      nearest = i;
    }
  }
  return nearest;
}

// The splat's value at one surface point, as cache_splat.comp writes it and the CPU reference
// (src/ic/cpu_cache.cpp) reproduces it: xyz the interpolated E, or where no record has weight the
// nearest record's E (else `fallback`, the records' mean); w the weight sum (0 there). With
// with_value false only the weights (the coverage the coarse-to-fine selection reads).
INLINE vec4 ic_splat_point(vec3 x, vec3 n, uint tile, IcPush p, bool with_value, vec3 fallback) {
  vec4 s = ic_interpolate(x, n, tile, p, with_value);
  if (!with_value) return vec4(0.0f, 0.0f, 0.0f, s.w);
  if (s.w > 0.0f) return vec4(vec3(s.x, s.y, s.z) / s.w, s.w);
  uint nearest = ic_nearest_record(x, n, tile);
  return vec4(nearest != k_ic_no_record ? ic_record(nearest).irradiance : fallback, 0.0f);
}

ICVK_END
#endif
