// volume_cache.h: volumetric radiance records (Jarosz, Donner, Zwicker, Jensen 2008), the same code
// on the GPU (passes/vc_gather.comp, passes/vc_march.comp) and the CPU (tests, the host's site
// selection). Only with ICVK_MEDIA.
//
// A record at a point x of a medium holds the incident radiance L(x, w) (w towards where the light
// comes from) projected onto the real spherical harmonics of bands 0..2, per channel, and the
// translational gradient of each coefficient. The light scattered towards a camera ray travelling
// along d is then, by Funk-Hecke for a Henyey-Greenstein phase function (coefficients g^l),
//   L_s(x, d) = sum_lm g^l c_lm Y_lm(d),
// so one record serves every viewing direction. Band 2 keeps the error of the truncation below
// |g|^3 of the incident light's band-3 part: right for |g| up to about 0.5 (docs/media.md).
//
// What a record holds: all the in-scattered light, single and multiple scattering.
//   - single scattering by light sampling: one point of an emissive triangle (and one sky direction)
//     per sample, its radiance L_e T / pdf projected at its direction;
//   - multiple scattering by stratified directions over the sphere, each a path traced on by the
//     path tracer (continue_path from bounce 1), whose light after one more scattering or bounce
//     (PathSample.indirect) is the incident radiance less the emission seen directly.
//   Not MIS-combined: the weights' change with x would be part of the gradient. Measured in a
//   furnace (an emitting enclosure): MIS without those terms gave band 0 a gradient of 14 % of its
//   value per unit length where there is none; light sampling alone is exact, but noisier when
//   the emitters are large and near.
// Gradients (d c_lm / d x), per sample:
//   - light samples, with the light point y fixed: the analytic derivatives of 1/|y-x|^2, of the
//     light's cosine and of Y_lm(w), and the transmittance's derivative taken by central differences
//     of the same transmittance estimator (exact to O(h^2) for homogeneous media, whose
//     transmittance is deterministic; common random numbers for grids);
//   - direction samples, with w fixed: the radiance arriving along w is T(s) L_surface plus the light
//     scattered along the segment [0, s] to the first surface; moving x moves s (the surface's plane)
//     and the media the segment crosses. With the in-scattered radiance along the segment taken as
//     the record's own mean Lbar, d/dx of it is grad T(s) (L_surface - albedo Lbar) for a
//     homogeneous medium (the integral of T sigma_s along the segment is albedo (1 - T(s))). The
//     path's light when its first flight reached the surface estimates T(s) L_surface, so its
//     sample adds L grad(ln T); every sample adds -albedo grad T(s) Lbar, whose Lbar is known at the
//     end. In a furnace (albedo 1, Lbar = L_surface) the two cancel: no gradient.
//   - the interior of each segment: the light scattered along it changes as x moves at the rate the
//     in-scattered light L_i changes there, taken as constant over the record: this adds
//     M_k grad L_i to grad c_k, M_k = integral of Y_k albedo (1 - T(s)). grad L_i itself comes from
//     the same samples: where L_i changes linearly, the light scattered along the segment towards
//     x is albedo (1 - T(s)) L_i + q(s) w . grad L_i, q(s) = integral_0^s t sigma_s T(t) dt, so band 1
//     of the scattered light, less M_1 Lbar, is a 3 x 3 linear map of grad L_i (the first-moment or
//     "flux" relation of diffusion theory, here without its infinite-medium assumption), solved per
//     channel when the record is finished (src/render/volume_records.cpp).
// The record's radius from its gradient: the first-order change |grad L| r stays below a L for
// r <= a L / |grad L| (luminance of the band-0 coefficient), clamped to [r_min, r_max].
#ifndef ICVK_SHARED_VOLUME_CACHE_H
#define ICVK_SHARED_VOLUME_CACHE_H
#include "prelude.h"
#include "media.h"
#include "media_shading.h"
#include "path_tracer.h"

ICVK_BEGIN

// A record's floats: position xyz, radius, medium, three unused; then the coefficients of bands
// 0..2 (9 x rgb) and their gradients (9 x 3 axes x rgb).
const uint k_vc_header_floats = 8u;
const uint k_vc_coefficient_floats = 27u;
const uint k_vc_gradient_floats = 81u;
const uint k_vc_record_floats = k_vc_header_floats + k_vc_coefficient_floats + k_vc_gradient_floats;
// A gather invocation's partial sums (VcSums, flattened by vc_sum_float): at these offsets.
const uint k_vc_sum_c = 0u;          // 9 x rgb
const uint k_vc_sum_grad = 27u;      // 27 x rgb
const uint k_vc_sum_lbar = 108u;     // 27 x rgb
const uint k_vc_sum_interior = 189u; // 9 x rgb
const uint k_vc_sum_band1 = 216u;    // 3 x rgb
const uint k_vc_sum_flux = 225u;     // 9 x rgb
const uint k_vc_sum_rays = 252u;
const uint k_vc_sum_floats = 253u;
const float k_vc_y0 = 0.28209479177387814f;  // 1 / (2 sqrt(pi))
const float k_vc_y1 = 0.4886025119029199f;   // sqrt(3 / (4 pi))
const float k_vc_y2 = 1.0925484305920792f;   // sqrt(15 / (4 pi))
const float k_vc_y20 = 0.31539156525252005f; // sqrt(5 / (16 pi))
const float k_vc_y22 = 0.5462742152960396f;  // sqrt(15 / (16 pi))

// The real spherical harmonics of bands 0..2 at unit w, in the order (0,0), (1,-1), (1,0), (1,1),
// (2,-2), (2,-1), (2,0), (2,1), (2,2).
INLINE float vc_sh(uint k, vec3 w) {
  if (k == 0u) return k_vc_y0;
  if (k == 1u) return k_vc_y1 * w.y;
  if (k == 2u) return k_vc_y1 * w.z;
  if (k == 3u) return k_vc_y1 * w.x;
  if (k == 4u) return k_vc_y2 * w.x * w.y;
  if (k == 5u) return k_vc_y2 * w.y * w.z;
  if (k == 6u) return k_vc_y20 * (3.0f * w.z * w.z - 1.0f);
  if (k == 7u) return k_vc_y2 * w.x * w.z;
  return k_vc_y22 * (w.x * w.x - w.y * w.y);
}
// The gradient of vc_sh(k, .) as a polynomial in w's components.
INLINE vec3 vc_sh_gradient(uint k, vec3 w) {
  if (k == 0u) return vec3(0.0f);
  if (k == 1u) return vec3(0.0f, k_vc_y1, 0.0f);
  if (k == 2u) return vec3(0.0f, 0.0f, k_vc_y1);
  if (k == 3u) return vec3(k_vc_y1, 0.0f, 0.0f);
  if (k == 4u) return k_vc_y2 * vec3(w.y, w.x, 0.0f);
  if (k == 5u) return k_vc_y2 * vec3(0.0f, w.z, w.y);
  if (k == 6u) return vec3(0.0f, 0.0f, 6.0f * k_vc_y20 * w.z);
  if (k == 7u) return k_vc_y2 * vec3(w.z, 0.0f, w.x);
  return k_vc_y22 * vec3(2.0f * w.x, -2.0f * w.y, 0.0f);
}
// Funk-Hecke's factor g^l of coefficient k.
INLINE float vc_band_factor(uint k, float g) { return k == 0u ? 1.0f : (k < 4u ? g : g * g); }

// The medium at point p (k_no_medium outside every one) and its coefficients there.
struct VcMediumPoint {
  uint medium;
  vec3 sigma_s;
  vec3 sigma_t;
};
INLINE VcMediumPoint vc_medium_at(uint features, vec3 p) {
  VcMediumPoint mp;
  mp.medium = k_no_medium;
  mp.sigma_s = vec3(0.0f);
  mp.sigma_t = vec3(0.0f);
  uint count = scene_medium_count();
  for (uint i = 0u; i < count; ++i) {
    GpuMedium m = scene_medium(i);
    bool inside = m.bounds == k_medium_everywhere ||
                  (all(greaterThanEqual(p, m.box_min)) && all(lessThanEqual(p, m.box_max)));
    if (!inside) continue;
    float density = medium_has_grid(features, m) ? medium_density(m, p) : 1.0f;
    mp.medium = i;
    mp.sigma_s = m.sigma_s * density;
    mp.sigma_t = medium_sigma_t(m) * density;
    return mp;
  }
  return mp;
}
// sigma_s / sigma_t per channel (0 where nothing interacts).
INLINE vec3 vc_albedo(vec3 sigma_s, vec3 sigma_t) {
  return vec3(sigma_t.x > 0.0f ? sigma_s.x / sigma_t.x : 0.0f, sigma_t.y > 0.0f ? sigma_s.y / sigma_t.y : 0.0f,
              sigma_t.z > 0.0f ? sigma_s.z / sigma_t.z : 0.0f);
}

// A gather's partial sums (one invocation's samples of one record).
struct VcSums {
  vec3 c[9];
  vec3 grad[27];  // [3 k + axis]
  vec3 lbar[27];  // the Lbar terms: multiplied by Lbar when the record is finished
  vec3 interior[9];  // sum of 4 pi Y_k(w) albedo (1 - T(s)): the interior terms' weights
  vec3 band1[3];     // band 1 of the light scattered along the segments (first flights that scattered)
  vec3 flux[9];      // [3 i + j]: sum of 4 pi Y_(1,i)(w) w_j q(s), q(s) = integral_0^s t sigma_s T dt
  float rays;
};
INLINE VcSums vc_empty_sums() {
  VcSums s;
  for (uint k = 0u; k < 9u; ++k) s.c[k] = vec3(0.0f);
  for (uint k = 0u; k < 27u; ++k) {
    s.grad[k] = vec3(0.0f);
    s.lbar[k] = vec3(0.0f);
  }
  for (uint k = 0u; k < 9u; ++k) {
    s.interior[k] = vec3(0.0f);
    s.flux[k] = vec3(0.0f);
  }
  for (uint k = 0u; k < 3u; ++k) s.band1[k] = vec3(0.0f);
  s.rays = 0.0f;
  return s;
}

INLINE vec3 vc_axis(uint a) { return vec3(a == 0u ? 1.0f : 0.0f, a == 1u ? 1.0f : 0.0f, a == 2u ? 1.0f : 0.0f); }

// Adds incident radiance `value` from unit direction w to the coefficients, with its gradient
// (value_grad[axis], w fixed) and, for a light point at distance `dist`, the turning of w
// (dw/dx = -(I - w w^T) / dist; 0 for a direction sample, dist = 0).
INLINE void vc_add(INOUT(VcSums) s, vec3 w, vec3 value, vec3 value_grad0, vec3 value_grad1, vec3 value_grad2, float dist) {
  for (uint k = 0u; k < 9u; ++k) {
    float y = vc_sh(k, w);
    s.c[k] += value * y;
    vec3 turn = vec3(0.0f);
    if (dist > 0.0f) {
      vec3 gy = vc_sh_gradient(k, w);
      turn = -(gy - dot(gy, w) * w) / dist;  // d Y_k / d x
    }
    s.grad[3u * k] += value_grad0 * y + value * turn.x;
    s.grad[3u * k + 1u] += value_grad1 * y + value * turn.y;
    s.grad[3u * k + 2u] += value_grad2 * y + value * turn.z;
  }
}

// The transmittance from x to point y (the light samples take its central differences in x).
INLINE vec3 vc_transmittance_to(uint features, vec3 x, vec3 y, uint seed) {
  vec3 to = y - x;
  float dist = length(to);
  return media_transmittance(features, x, to / max(dist, 1e-30f), dist, seed);
}

// One light sample at record point x: single scattering's incident radiance, phase-free, with its
// gradient. Counts shadow rays.
INLINE void vc_light_sample(FrameUniforms f, uint features, vec3 x, float h, uvec4 h_light, vec2 u_sky, bool triangles,
                            INOUT(VcSums) s) {
  if (triangles && (features & k_feature_lights) != 0u && f.light_count > 0u) {
    LightPoint lp = sample_light_point(f, x, h_light);
    if (light_point_usable(lp)) {
      s.rays += 1.0f;
      if (!trace_any(prepare_ray(x, lp.to, 0.0f), 1.0f)) {
        uint seed = media_seed(h_light.x, h_light.w);
        vec3 tr = vc_transmittance_to(features, x, lp.target, seed);
        float dist = sqrt(lp.dist2);
        // L_e T cos_l / (p_A dist^2), p_A = select_pdf / area.
        float geometry = lp.cos_l * lp.light.area / (lp.light.select_pdf * lp.dist2);
        vec3 value = lp.light.emission * tr * geometry;
        // d/dx ln(cos_l / dist^2): d cos_l / dx = (n + cos_l w) / dist (cos_l = -n.w, dw/dx above),
        // d ln(1 / dist^2) / dx = 2 w / dist.
        vec3 dgeo = (lp.normal + lp.cos_l * lp.wi) / (dist * lp.cos_l) + 2.0f * lp.wi / dist;
        vec3 g[3];
        for (uint a = 0u; a < 3u; ++a) {
          vec3 e = h * vc_axis(a);
          vec3 dtr = (vc_transmittance_to(features, x + e, lp.target, seed) -
                      vc_transmittance_to(features, x - e, lp.target, seed)) / (2.0f * h);
          g[a] = lp.light.emission * geometry * (dtr + tr * dgeo[a]);
        }
        vc_add(s, lp.wi, value, g[0], g[1], g[2], dist);
      }
    }
  }
  if ((features & k_feature_sky) != 0u) {
    vec3 wi = uniform_sphere(u_sky);
    s.rays += 1.0f;
    if (!trace_any(prepare_ray(x, wi, 0.0f), k_ray_far)) {
      uint seed = media_seed(h_light.y, h_light.z);
      vec3 tr = media_transmittance(features, x, wi, k_ray_far, seed);
      vec3 g[3];
      for (uint a = 0u; a < 3u; ++a) {
        vec3 e = h * vc_axis(a);
        g[a] = (media_transmittance(features, x + e, wi, k_ray_far, seed) -
                media_transmittance(features, x - e, wi, k_ray_far, seed)) * (f.sky_radiance / (2.0f * h * k_sky_sphere_pdf));
      }
      vc_add(s, wi, tr * f.sky_radiance / k_sky_sphere_pdf, g[0], g[1], g[2], 0.0f);
    }
  }
}

// The uniform-sphere direction of stratum j of n = nz * nphi strata (z in nz bands, phi in nphi).
INLINE vec3 vc_stratum_direction(uint j, uint nz, uint nphi, vec2 u) {
  float z = 1.0f - 2.0f * (float(j / nphi) + u.x) / float(nz);
  float r = sqrt(max(0.0f, 1.0f - z * z));
  vec2 cs = cos_sin_turns((float(j % nphi) + u.y) / float(nphi));
  return vec3(cs.x * r, cs.y * r, z);
}

// One direction sample at record point x (stratum j of nz x nphi): the multiple scattering along w,
// its estimate 4 pi L(w) (pdf 1 / (4 pi); equal-area strata), with its gradient terms.
INLINE void vc_direction_sample(FrameUniforms f, uint features, vec3 x, VcMediumPoint here, float h, uint stream,
                                uint sample_index, uint j, uint nz, uint nphi, INOUT(VcSums) s) {
  vec4 u = rng_vec4(rng_hash(stream, 2u, sample_index, f.seed));
  vec3 w = vc_stratum_direction(j, nz, nphi, vec2(u.z, u.w));
  const float weight = 4.0f * k_pi;
  PathSample ps = empty_path_sample();
  continue_path(f, features, stream, sample_index, x, w, vec3(1.0f), k_inv_four_pi, 1u, ps);
  s.rays += float(ps.rays);
  vec3 value = ps.indirect * weight;
  // The segment to the first surface and how it moves with x: s(x + e) = s - (n.e) / (n.w); a
  // grazing hit's derivative is bounded at |n.w| = 0.1.
  float t = ps.first_hit_t;
  bool hit = t < k_ray_far;
  vec3 n = ps.first_hit_ng;
  float nw = dot(n, w);
  nw = nw < 0.0f ? min(nw, -0.1f) : max(nw, 0.1f);
  uint seed = media_seed(stream * 0x2545f491u, sample_index ^ 0x9e3779b9u);
  vec3 tr = media_transmittance(features, x, w, t, seed);
  vec3 albedo = vc_albedo(here.sigma_s, here.sigma_t);
  vec3 g[3];
  vec3 lb[3];
  for (uint a = 0u; a < 3u; ++a) {
    vec3 e = h * vc_axis(a);
    float ds = hit ? -n[a] * h / nw : 0.0f;
    vec3 dtr = (media_transmittance(features, x + e, w, t + ds, seed) - media_transmittance(features, x - e, w, t - ds, seed)) /
               (2.0f * h);
    // The path's light is T L_surface when its first flight reached the surface: times grad ln T.
    vec3 dlog = vec3(tr.x > 0.0f ? dtr.x / tr.x : 0.0f, tr.y > 0.0f ? dtr.y / tr.y : 0.0f, tr.z > 0.0f ? dtr.z / tr.z : 0.0f);
    g[a] = ps.first_in_medium ? vec3(0.0f) : value * dlog;
    lb[a] = -albedo * dtr * weight;
  }
  vc_add(s, w, value, g[0], g[1], g[2], 0.0f);
  // Paths that end at their first vertex (max_depth 1) bring no light scattered along the segment.
  if (f.max_depth < 2u) return;
  for (uint k = 0u; k < 9u; ++k) {
    float y = vc_sh(k, w);
    for (uint a = 0u; a < 3u; ++a) s.lbar[3u * k + a] += lb[a] * y;
    s.interior[k] += albedo * (vec3(1.0f) - tr) * (weight * y);
  }
  // The interior's first moment: how the light scattered along the segment leans with w when the
  // in-scattered light changes linearly, q(s) w . grad L_i, q(s) = integral over the medium's part
  // [0, s_m] of t sigma_s exp(-sigma_t t) (homogeneous; at x's coefficients for a grid).
  float s_m = here.medium != k_no_medium ? medium_interval(scene_medium(here.medium), x, w, t).y : 0.0f;
  vec3 q = vec3(0.0f);
  for (uint c = 0u; c < 3u; ++c) {
    float st = here.sigma_t[c];
    float tau = st * min(s_m, 1e6f);
    q[c] = st > 0.0f ? here.sigma_s[c] / (st * st) * (1.0f - exp(-tau) * (1.0f + tau)) : 0.0f;
  }
  for (uint i = 0u; i < 3u; ++i) {
    float y = vc_sh(1u + i, w);
    if (ps.first_in_medium) s.band1[i] += value * y;
    for (uint a = 0u; a < 3u; ++a) s.flux[3u * i + a] += q * (weight * y * w[a]);
  }
}

// Float i of the sums' flat layout (k_vc_sum_*).
INLINE float vc_sum_float(VcSums s, uint i) {
  if (i < k_vc_sum_grad) return s.c[i / 3u][i % 3u];
  if (i < k_vc_sum_lbar) return s.grad[(i - k_vc_sum_grad) / 3u][(i - k_vc_sum_grad) % 3u];
  if (i < k_vc_sum_interior) return s.lbar[(i - k_vc_sum_lbar) / 3u][(i - k_vc_sum_lbar) % 3u];
  if (i < k_vc_sum_band1) return s.interior[(i - k_vc_sum_interior) / 3u][(i - k_vc_sum_interior) % 3u];
  if (i < k_vc_sum_flux) return s.band1[(i - k_vc_sum_band1) / 3u][(i - k_vc_sum_band1) % 3u];
  if (i < k_vc_sum_rays) return s.flux[(i - k_vc_sum_flux) / 3u][(i - k_vc_sum_flux) % 3u];
  return s.rays;
}

// Samples [first, first + count) of the n = nz * nphi samples of the record at x (stream: the
// record's). Each sample is one light sample (of the sky, and of the emissive triangles when
// `triangles`: else the march computes their single scattering) and one direction sample; the sums are not yet
// divided by n, nor the Lbar terms multiplied by Lbar (both in src/render/volume_records.h).
INLINE VcSums vc_gather(FrameUniforms f, uint features, vec3 x, float h, uint stream, uint first, uint count, uint nz,
                        uint nphi, bool triangles) {
  VcSums s = vc_empty_sums();
  VcMediumPoint here = vc_medium_at(features, x);
  uint last = min(first + count, nz * nphi);  // the last chunk may be short
  for (uint k = first; k < last; ++k) {
    uvec4 h_light = rng_hash(stream, 1u, k, f.seed);
    vec4 u = rng_vec4(rng_hash(stream, 2u, k, f.seed));
    vc_light_sample(f, features, x, h, h_light, vec2(u.x, u.y), triangles, s);
    vc_direction_sample(f, features, x, here, h, stream, k, k, nz, nphi, s);
  }
  return s;
}

// The weight of a record of radius R at distance d: 1 - d / R, 0 beyond R (continuous, so the
// interpolated light is continuous wherever some record reaches).
INLINE float vc_weight(vec3 record_position, float radius, vec3 x) {
  return max(0.0f, 1.0f - length(x - record_position) / radius);
}

// The per-coefficient factors g^l Y_lm(d) of the light scattered towards a camera ray travelling
// along d in a medium of asymmetry g (the file's header).
struct VcView {
  float lambda[9];
};
INLINE VcView vc_view(vec3 d, float g) {
  VcView v;
  for (uint k = 0u; k < 9u; ++k) v.lambda[k] = vc_band_factor(k, g) * vc_sh(k, d);
  return v;
}

#ifdef ICVK_VC_LOOKUP
// The includer provides the records and the lookup grid:
//   float vc_record_float(uint i);  uint vc_cell_first(uint cell);  uint vc_cell_entry(uint j);

// The light scattered towards the view at x by the records of `medium` whose sphere holds x, each
// extrapolated by its gradient (clamped to [1/4, 4] times its own value, per channel), weighted:
// sum w L (xyz) and sum w (w).
INLINE vec4 vc_lookup(VcPush p, vec3 x, uint medium, VcView view) {
  vec3 cell_f = floor((x - p.grid_origin) / p.cell_size);
  if (any(lessThan(cell_f, vec3(0.0f))) ||
      any(greaterThanEqual(cell_f, vec3(float(p.grid_dims.x), float(p.grid_dims.y), float(p.grid_dims.z)))))
    return vec4(0.0f);
  uint cell = (uint(cell_f.z) * p.grid_dims.y + uint(cell_f.y)) * p.grid_dims.x + uint(cell_f.x);
  vec3 sum = vec3(0.0f);
  float weights = 0.0f;
  uint last = vc_cell_first(cell + 1u);
  for (uint j = vc_cell_first(cell); j < last; ++j) {
    uint base = vc_cell_entry(j) * k_vc_record_floats;
    vec3 at = vec3(vc_record_float(base), vc_record_float(base + 1u), vc_record_float(base + 2u));
    float w = vc_weight(at, vc_record_float(base + 3u), x);
    if (!(w > 0.0f) || uint(vc_record_float(base + 4u)) != medium) continue;
    vec3 dx = x - at;
    vec3 own = vec3(0.0f);
    vec3 moved = vec3(0.0f);
    for (uint k = 0u; k < 9u; ++k) {
      uint c = base + k_vc_header_floats + 3u * k;
      uint gb = base + k_vc_header_floats + k_vc_coefficient_floats + 9u * k;
      vec3 ck = vec3(vc_record_float(c), vc_record_float(c + 1u), vc_record_float(c + 2u));
      vec3 gx = vec3(vc_record_float(gb), vc_record_float(gb + 1u), vc_record_float(gb + 2u));
      vec3 gy = vec3(vc_record_float(gb + 3u), vc_record_float(gb + 4u), vc_record_float(gb + 5u));
      vec3 gz = vec3(vc_record_float(gb + 6u), vc_record_float(gb + 7u), vc_record_float(gb + 8u));
      own += view.lambda[k] * ck;
      moved += view.lambda[k] * (dx.x * gx + dx.y * gy + dx.z * gz);
    }
    own = max(own, vec3(0.0f));
    sum += w * clamp(own + moved, 0.25f * own, 4.0f * own);
    weights += w;
  }
  return vec4(sum, weights);
}

// Single scattering of the emissive triangles along the part [t0, t1] of the camera ray o + t d in
// medium m: one light point, and a distance drawn by equiangular sampling towards it (Kulla and
// Fajardo 2012: density proportional to 1 / r^2 along the ray, which the light's 1 / r^2 cancels),
// its shadow ray, the transmittances from the camera and to the light, sigma_s and the phase.
INLINE vec3 vc_direct_single(FrameUniforms f, uint features, GpuMedium m, vec3 o, vec3 d, float t0, float t1, uvec4 h,
                             INOUT(uint) rays) {
  if ((features & k_feature_lights) == 0u || f.light_count == 0u || !(t1 > t0)) return vec3(0.0f);
  // The light point first (from the ray's origin: only its position is used), then the distance.
  LightPoint at = sample_light_point(f, o, h);
  float along = dot(at.target - o, d);
  float dist_ray = max(length(at.target - (o + along * d)), 1e-6f);
  float a0 = atan((t0 - along) / dist_ray);
  float a1 = atan((t1 - along) / dist_ray);
  uint seed = media_seed(h.x ^ h.z, h.y ^ h.w);
  float t = clamp(along + dist_ray * tan(mix(a0, a1, media_random(seed))), t0, t1);
  float pdf_t = dist_ray / ((a1 - a0) * (dist_ray * dist_ray + (t - along) * (t - along)));
  vec3 x = o + t * d;
  LightPoint lp = light_point_seen_from(at, x);
  if (!light_point_usable(lp) || !(pdf_t > 0.0f)) return vec3(0.0f);
  rays += 1u;
  if (trace_any(prepare_ray(x, lp.to, 0.0f), 1.0f)) return vec3(0.0f);
  float density = medium_has_grid(features, m) ? medium_density(m, x) : 1.0f;
  vec3 tr = media_transmittance(features, o, d, t, seed) *
            media_transmittance(features, x, lp.wi, sqrt(lp.dist2), seed ^ 0x5bd1e995u);
  float geometry = lp.cos_l * lp.light.area / (lp.light.select_pdf * lp.dist2);
  return tr * m.sigma_s * density * lp.light.emission * (hg_phase(m.g, dot(d, lp.wi)) * geometry / pdf_t);
}

// The light the media scatter towards the camera along the segment [0, t_hit] of the ray o + t d,
// from the records: each medium's part of the ray in steps of at most p.march_step (one point per
// step, at `jitter` of it), the step's in-scattering L_s(x) albedo (1 - exp(-sigma_t dt))
// attenuated by the transmittance before it (exact within a step for a homogeneous medium).
// xyz: the light; w: the steps no record reached (they took p.fallback); the steps in `steps`.
INLINE vec4 vc_march(FrameUniforms f, uint features, VcPush p, vec3 o, vec3 d, float t_hit, float jitter, uint stream,
                     uint ray, INOUT(float) steps, INOUT(uint) rays) {
  vec3 light = vec3(0.0f);
  float missed = 0.0f;
  uint count = scene_medium_count();
  for (uint i = 0u; i < count; ++i) {
    GpuMedium m = scene_medium(i);
    vec2 span = medium_interval(m, o, d, t_hit);
    if (!(span.y > span.x)) continue;
    // A medium everywhere on an escaping ray: beyond 20 mean free paths nothing comes back.
    vec3 st = medium_sigma_t(m);
    if (!medium_has_grid(features, m)) span.y = min(span.y, span.x + 60.0f / max(st.x + st.y + st.z, 1e-6f));
    // The transmittance to the interval: media do not overlap, so only those before it.
    vec3 tr = media_transmittance(features, o, d, span.x, media_seed(floatBitsToUint(jitter), i));
    VcView view = vc_view(d, m.g);
    uint n = uint(clamp(ceil((span.y - span.x) / p.march_step), 1.0f, 1024.0f));
    float dt = (span.y - span.x) / float(n);
    for (uint k = 0u; k < n; ++k) {
      vec3 x = o + (span.x + (float(k) + jitter) * dt) * d;
      float density = medium_has_grid(features, m) ? medium_density(m, x) : 1.0f;
      vec3 sigma_t = medium_sigma_t(m) * density;
      vec3 step_tr = exp3(-sigma_t * dt);
      vec4 found = vc_lookup(p, x, i, view);
      vec3 ls = found.w > 0.0f ? vec3(found.x, found.y, found.z) / found.w : p.fallback;
      if (!(found.w > 0.0f)) missed += 1.0f;
      light += tr * ls * vc_albedo(m.sigma_s * density, sigma_t) * (vec3(1.0f) - step_tr);
      tr *= step_tr;
    }
    steps += float(n);
    if ((p.flags & k_vc_single_in_records) == 0u) {
      vec3 single = vec3(0.0f);
      for (uint k = 0u; k < p.single_samples; ++k)
        single += vc_direct_single(f, features, m, o, d, span.x, span.y,
                                   rng_hash(stream, 8u + i, ray * p.single_samples + k, f.seed), rays);
      light += single / float(max(p.single_samples, 1u));
    }
  }
  return vec4(light, missed);
}
// Pixel (x, y) of the march: p.subpixels^2 stratified rays, each marched to its first surface.
// xyz: their mean light; w: the fraction of their steps no record reached. Counts rays.
INLINE vec4 vc_pixel(FrameUniforms f, uint features, VcPush p, uint x, uint y, INOUT(uint) rays) {
  uint stream = y * f.width + x;
  vec3 light = vec3(0.0f);
  float missed = 0.0f, steps = 0.0f;
  uint n = max(p.subpixels, 1u);
  for (uint j = 0u; j < n * n; ++j) {
    vec4 u = rng_vec4(rng_hash(stream, 0u, j, f.seed));
    vec3 d = camera_direction(f, float(x) + (float(j % n) + u.x) / float(n), float(y) + (float(j / n) + u.y) / float(n));
    RayHit hit;
    rays += 1u;
    float t_hit = trace_closest(prepare_ray(f.cam_position, d, 0.0f), k_ray_far, hit) ? hit.t : k_ray_far;
    vec4 m = vc_march(f, features, p, f.cam_position, d, t_hit, u.z, stream, j, steps, rays);
    light += vec3(m.x, m.y, m.z);
    missed += m.w;
  }
  return vec4(light / float(n * n), steps > 0.0f ? missed / steps : 0.0f);
}
#endif

ICVK_END
#endif
