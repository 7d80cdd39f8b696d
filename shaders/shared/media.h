// media.h: participating media along a ray: where a ray is inside a medium, its transmittance,
// free-flight distance sampling, and the Henyey-Greenstein phase function. Homogeneous media in
// closed form (Beer-Lambert, exact inversion); heterogeneous ones (a density grid) by delta
// tracking and ratio tracking against per-brick majorants, compiled only with k_feature_media_grid.
// docs/media.md has the estimators and why they are unbiased.
//
// Compiled only into kernels that define ICVK_MEDIA (passes/pathtrace_media.comp) and into the
// CPU twin (render/cpu_shading.h), so that a scene without media runs the SPIR-V it ran before.
// The includer defines:
//   GpuMedium scene_medium(uint i);  uint scene_medium_count();  float scene_media_data(uint i);
// Media do not overlap (the scene loader refuses it), so along a ray the media intervals follow
// one another and the coefficients are piecewise constant.
#ifndef ICVK_SHARED_MEDIA_H
#define ICVK_SHARED_MEDIA_H
#include "prelude.h"
#include "frame.h"
#include "ray.h"
#include "rng.h"
#include "features.h"
#include "trig.h"
#include "types.h"

ICVK_BEGIN

const uint k_medium_box = 0u;
const uint k_medium_everywhere = 1u;
const uint k_max_media = 8u;
const uint k_no_medium = 0xffffffffu;
const uint k_no_grid = 0xffffffffu;
// Bounds on the tracking loops (lavapipe also caps a loop at 65535 iterations): tentative
// collisions per brick, and bricks per ray. Majorants per brick keep the first near the brick's
// optical thickness; a walk that reaches it ends its path (delta tracking) or is opaque (ratio
// tracking): a bias toward dark, never toward light (docs/media.md). The loader refuses grids a
// ray could cross in more bricks than the second (scene/media_reader.cpp).
const uint k_max_collisions_per_brick = 256u;
const uint k_max_bricks_per_ray = 512u;
const float k_inv_four_pi = 0.07957747154594767f;

INLINE vec3 medium_sigma_t(GpuMedium m) { return m.sigma_s + m.sigma_a; }

// The part [t0, t1] of the ray origin + t dir, t in [0, t_max], that lies in medium m (unit dir);
// empty when t0 >= t1.
INLINE vec2 medium_interval(GpuMedium m, vec3 origin, vec3 dir, float t_max) {
  if (m.bounds == k_medium_everywhere) return vec2(0.0f, t_max);
  vec3 inv = vec3(1.0f / nonzero(dir.x), 1.0f / nonzero(dir.y), 1.0f / nonzero(dir.z));
  vec3 a = (m.box_min - origin) * inv;
  vec3 b = (m.box_max - origin) * inv;
  vec3 lo = min(a, b);
  vec3 hi = max(a, b);
  float t0 = max(max(lo.x, lo.y), max(lo.z, 0.0f));
  float t1 = min(min(hi.x, hi.y), min(hi.z, t_max));
  return vec2(t0, t1);
}

INLINE float channel_of(vec3 v, uint c) { return c == 0u ? v.x : (c == 1u ? v.y : v.z); }
INLINE vec3 exp3(vec3 v) { return vec3(exp(v.x), exp(v.y), exp(v.z)); }

// The random numbers of a tracking loop: a PCG step and its output permutation (O'Neill 2014),
// from a seed word of the path's hash.
INLINE float media_random(INOUT(uint) state) {
  state = state * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return rng_unit_float((word >> 22u) ^ word);
}
// A seed from two hash words, for a tracking loop that must not reuse another's numbers.
INLINE uint media_seed(uint a, uint b) { return a * 0x9e3779b9u ^ (b + 0x7f4a7c15u); }

INLINE bool medium_has_grid(uint features, GpuMedium m) {
  return (features & k_feature_media_grid) != 0u && m.grid_offset != k_no_grid;
}

// The density of m's grid at table-space point p: trilinear between voxel centres (voxel
// (i, j, k) holds the density at its centre), 0 outside the grid.
INLINE float medium_density(GpuMedium m, vec3 p) {
  vec3 dims = vec3(float(m.grid_dims.x), float(m.grid_dims.y), float(m.grid_dims.z));
  vec3 g = (p - m.box_min) / (m.box_max - m.box_min) * dims - vec3(0.5f);
  vec3 fl = floor(g);
  vec3 w = g - fl;
  float sum = 0.0f;
  for (uint c = 0u; c < 8u; ++c) {
    int x = int(fl.x) + int(c & 1u);
    int y = int(fl.y) + int((c >> 1u) & 1u);
    int z = int(fl.z) + int((c >> 2u) & 1u);
    if (x < 0 || y < 0 || z < 0 || x >= int(m.grid_dims.x) || y >= int(m.grid_dims.y) || z >= int(m.grid_dims.z)) continue;
    float wx = (c & 1u) != 0u ? w.x : 1.0f - w.x;
    float wy = ((c >> 1u) & 1u) != 0u ? w.y : 1.0f - w.y;
    float wz = ((c >> 2u) & 1u) != 0u ? w.z : 1.0f - w.z;
    uint index = (uint(z) * m.grid_dims.y + uint(y)) * m.grid_dims.x + uint(x);
    sum += wx * wy * wz * scene_media_data(m.grid_offset + index);
  }
  return sum;
}

// A walk through the bricks of m's majorant grid along the part [t0, t1] of a ray (3D DDA,
// Amanatides and Woo 1987). Brick b spans cells [b B, (b + 1) B) of the voxel lattice; its
// majorant bounds the trilinear density anywhere in it (render/scene_tables.cpp).
struct BrickWalk {
  ivec3 cell;
  ivec3 step;
  vec3 t_next;   // the ray parameter at which the walk crosses the next brick face, per axis
  vec3 t_delta;  // the parameter span of one brick, per axis
  float t;       // where the current brick's part of the ray starts
  float t_end;
};

INLINE BrickWalk brick_walk_start(GpuMedium m, vec3 origin, vec3 dir, float t0, float t1) {
  BrickWalk w;
  vec3 bricks = vec3(float(m.grid_dims.x), float(m.grid_dims.y), float(m.grid_dims.z)) / float(m.grid_dims.w);
  vec3 scale = bricks / (m.box_max - m.box_min);  // bricks per table-space unit
  vec3 q = (origin + t0 * dir - m.box_min) * scale;
  vec3 qd = dir * scale;
  ivec3 last = ivec3(int(m.brick_dims.x) - 1, int(m.brick_dims.y) - 1, int(m.brick_dims.z) - 1);
  w.cell = clamp(ivec3(int(floor(q.x)), int(floor(q.y)), int(floor(q.z))), ivec3(0), last);
  w.step = ivec3(qd.x >= 0.0f ? 1 : -1, qd.y >= 0.0f ? 1 : -1, qd.z >= 0.0f ? 1 : -1);
  vec3 inv = vec3(1.0f / nonzero(qd.x), 1.0f / nonzero(qd.y), 1.0f / nonzero(qd.z));
  vec3 face = vec3(float(w.cell.x + (w.step.x > 0 ? 1 : 0)), float(w.cell.y + (w.step.y > 0 ? 1 : 0)),
                   float(w.cell.z + (w.step.z > 0 ? 1 : 0)));
  // Never behind the start (rounding can put q just past the clamped cell).
  w.t_next = max(vec3(t0) + (face - q) * inv, vec3(t0));
  w.t_delta = abs(inv);
  w.t = t0;
  w.t_end = t1;
  return w;
}

INLINE float brick_exit(BrickWalk w) { return min(min(w.t_next.x, w.t_next.y), min(w.t_next.z, w.t_end)); }

INLINE float brick_majorant(GpuMedium m, BrickWalk w) {
  uint index = (uint(w.cell.z) * m.brick_dims.y + uint(w.cell.y)) * m.brick_dims.x + uint(w.cell.x);
  return scene_media_data(m.brick_dims.w + index);
}

// Moves to the next brick; false when the walk has left the segment or the grid.
INLINE bool brick_walk_next(GpuMedium m, INOUT(BrickWalk) w) {
  float exit = brick_exit(w);
  if (exit >= w.t_end) return false;
  w.t = exit;
  if (w.t_next.x <= w.t_next.y && w.t_next.x <= w.t_next.z) {
    w.cell.x += w.step.x;
    w.t_next.x += w.t_delta.x;
  } else if (w.t_next.y <= w.t_next.z) {
    w.cell.y += w.step.y;
    w.t_next.y += w.t_delta.y;
  } else {
    w.cell.z += w.step.z;
    w.t_next.z += w.t_delta.z;
  }
  return w.cell.x >= 0 && w.cell.y >= 0 && w.cell.z >= 0 && w.cell.x < int(m.brick_dims.x) &&
         w.cell.y < int(m.brick_dims.y) && w.cell.z < int(m.brick_dims.z);
}

// Transmittance of the part [t0, t1] of a ray through grid medium m by ratio tracking (Novak et
// al. 2014): tentative collisions at the grey majorant's rate (the largest channel's), each
// multiplying T by 1 - sigma_t(x) / majorant; unbiased in every channel.
INLINE vec3 grid_transmittance(GpuMedium m, vec3 origin, vec3 dir, float t0, float t1, INOUT(uint) state) {
  vec3 tr = vec3(1.0f);
  vec3 sigma_t = medium_sigma_t(m);
  float sigma_max = max(sigma_t.x, max(sigma_t.y, sigma_t.z));
  BrickWalk w = brick_walk_start(m, origin, dir, t0, t1);
  for (uint b = 0u; b < k_max_bricks_per_ray; ++b) {
    float exit = brick_exit(w);
    float majorant = brick_majorant(m, w) * sigma_max;
    float t = w.t;
    bool left_brick = !(majorant > 0.0f);
    for (uint k = 0u; k < k_max_collisions_per_brick && !left_brick; ++k) {
      t += max(0.0f, -log(1.0f - media_random(state))) / majorant;
      left_brick = t >= exit;
      if (!left_brick) tr *= max(vec3(0.0f), vec3(1.0f) - medium_density(m, origin + t * dir) * sigma_t / majorant);
    }
    if (!left_brick) return vec3(0.0f);  // the collision cap: opaque rather than an unfinished estimate
    if (!(max(tr.x, max(tr.y, tr.z)) > 0.0f) || !brick_walk_next(m, w)) break;
  }
  return tr;
}

// Transmittance of the segment [0, t_max] of a ray (unit dir): Beer-Lambert through homogeneous
// media, ratio tracking through grids (its numbers from `seed`).
INLINE vec3 media_transmittance(uint features, vec3 origin, vec3 dir, float t_max, uint seed) {
  vec3 tau = vec3(0.0f);
  vec3 tr = vec3(1.0f);
  uint state = seed;
  uint count = scene_medium_count();
  for (uint i = 0u; i < count; ++i) {
    GpuMedium m = scene_medium(i);
    vec2 span = medium_interval(m, origin, dir, t_max);
    if (!(span.y > span.x)) continue;
    if (medium_has_grid(features, m)) {
      tr *= grid_transmittance(m, origin, dir, span.x, span.y, state);
    } else {
      tau += medium_sigma_t(m) * (span.y - span.x);
    }
  }
  return tr * exp3(-tau);
}


// A free flight along a ray segment: where it scatters (or that it passed the whole segment),
// its value per channel and its density per channel, had channel k been the one sampled.
struct MediumEvent {
  bool scattered;
  float t;        // the scattering distance (scattered only)
  uint medium;    // the medium it scattered in (scattered only)
  vec3 f;         // scattered: T(t) sigma_s(t); passed: T(t_max)
  vec3 pdf;       // scattered: sigma_t(t) T(t), per channel; passed: T(t_max)
};

// Delta tracking through grid medium m along [t0, t1] in channel `hero` (Woodcock et al. 1965),
// against each brick's majorant (the brick's density bound times sigma_t, per channel). Every
// tentative collision multiplies f and pdf by the same per-channel factors: T_maj sigma_n at a
// null collision, T_maj at a brick's end; at a real one (probability sigma_t / majorant in the
// hero channel) f takes T_maj sigma_s and pdf T_maj sigma_t, and the event scatters. Both are
// kept relative to the hero's pdf, so long walks neither underflow nor change the ratios.
INLINE void grid_flight(GpuMedium m, uint index, vec3 origin, vec3 dir, float t0, float t1, uint hero,
                        INOUT(uint) state, INOUT(MediumEvent) ev) {
  vec3 sigma_t = medium_sigma_t(m);
  BrickWalk w = brick_walk_start(m, origin, dir, t0, t1);
  for (uint b = 0u; b < k_max_bricks_per_ray; ++b) {
    float exit = brick_exit(w);
    vec3 majorant = brick_majorant(m, w) * sigma_t;
    float mh = channel_of(majorant, hero);
    float t = w.t;
    bool left_brick = false;
    for (uint k = 0u; k < k_max_collisions_per_brick && !left_brick; ++k) {
      float step = mh > 0.0f ? max(0.0f, -log(1.0f - media_random(state))) / mh : k_ray_far;
      if (t + step >= exit) {
        vec3 t_maj = exp3(-majorant * (exit - t));
        ev.f *= t_maj;
        ev.pdf *= t_maj;
        left_brick = true;
        continue;
      }
      t += step;
      vec3 t_maj = exp3(-majorant * step);
      float density = medium_density(m, origin + t * dir);
      vec3 st = density * sigma_t;
      if (media_random(state) * mh < channel_of(st, hero)) {
        ev.f *= t_maj * (density * m.sigma_s);
        ev.pdf *= t_maj * st;
        ev.scattered = true;
        ev.t = t;
        ev.medium = index;
        return;
      }
      vec3 sn = max(vec3(0.0f), majorant - st);
      ev.f *= t_maj * sn;
      ev.pdf *= t_maj * sn;
      float ph = channel_of(ev.pdf, hero);
      if (ph > 0.0f) {
        ev.f /= ph;
        ev.pdf /= ph;
      }
    }
    if (!left_brick) {  // the collision cap: the path ends here rather than leave the brick unfinished
      ev.f = vec3(0.0f);
      return;
    }
    if (!brick_walk_next(m, w)) return;
  }
}

// Samples the free-flight distance along [0, t_max] (unit dir) in channel `hero`. Homogeneous
// media: exactly, by inverting the hero's piecewise-linear optical depth with the first number
// of `seed` (the majorant of delta tracking would be sigma_t itself, with no null collisions:
// this is delta tracking in closed form). Grids: delta tracking (grid_flight). The
// exponential's memorylessness lets the homogeneous intervals share one target depth across the
// grids between them. Colour: the caller weights f by one-sample MIS over the channels (f / mean
// of pdf for one segment; continue_path keeps the product over a path's segments, hero
// wavelength sampling after Wilkie et al. 2014), unbiased in every channel with a bounded weight.
INLINE MediumEvent media_sample(uint features, vec3 origin, vec3 dir, float t_max, uint hero, uint seed) {
  MediumEvent ev;
  ev.scattered = false;
  ev.t = t_max;
  ev.medium = k_no_medium;
  ev.f = vec3(1.0f);
  ev.pdf = vec3(1.0f);
  uint state = seed;
  // The hero's optical depth to scatter at (>= 0: a GPU's log may err below 0 just under 1).
  float target = max(0.0f, -log(1.0f - rng_unit_float(seed)));
  vec3 tau = vec3(0.0f);                              // through homogeneous media so far
  float cursor = 0.0f;
  uint count = scene_medium_count();
  // Each step takes the next medium interval along the ray; there are at most `count`.
  for (uint step = 0u; step < count; ++step) {
    uint next = k_no_medium;
    vec2 next_span = vec2(t_max, t_max);
    for (uint i = 0u; i < count; ++i) {
      vec2 span = medium_interval(scene_medium(i), origin, dir, t_max);
      span.x = max(span.x, cursor);
      if (span.y > span.x && span.x < next_span.x) {
        next = i;
        next_span = span;
      }
    }
    if (next == k_no_medium) break;
    GpuMedium m = scene_medium(next);
    cursor = next_span.y;
    if (medium_has_grid(features, m)) {
      grid_flight(m, next, origin, dir, next_span.x, next_span.y, hero, state, ev);
      if (ev.scattered) break;
      continue;
    }
    vec3 sigma_t = medium_sigma_t(m);
    float sh = channel_of(sigma_t, hero);
    float left = target - channel_of(tau, hero);
    if (sh > 0.0f && sh * (next_span.y - next_span.x) > left) {
      float t = next_span.x + left / sh;
      tau += sigma_t * (t - next_span.x);
      vec3 tr = exp3(-tau);
      ev.scattered = true;
      ev.t = t;
      ev.medium = next;
      ev.f *= tr * m.sigma_s;
      ev.pdf *= tr * sigma_t;
      return ev;
    }
    tau += sigma_t * (next_span.y - next_span.x);
  }
  vec3 tr = exp3(-tau);
  ev.f *= tr;
  ev.pdf *= tr;
  return ev;
}

// The hero channel of a path, from a uniform number.
INLINE uint hero_channel(float u) { return min(uint(u * 3.0f), 2u); }

// One segment's MIS weight f / mean_k pdf_k (a segment sampled in a uniformly chosen channel).
INLINE vec3 media_segment_weight(MediumEvent ev) {
  float mean = (ev.pdf.x + ev.pdf.y + ev.pdf.z) / 3.0f;
  return mean > 0.0f ? ev.f / mean : vec3(0.0f);
}

// The Henyey-Greenstein phase function (1/sr) for the cosine between the direction light travelled
// and the direction it scatters into (g > 0: forward).
INLINE float hg_phase(float g, float cos_theta) {
  // Isotropic where hg_sample samples isotropically, so that sampling and evaluation agree.
  if (abs(g) < 1e-3f) return k_inv_four_pi;
  // 1 + g^2 - 2 g cos written as (1 - |g|)^2 + 2 |g| (1 -+ cos): a sum of non-negative terms, so
  // no cancellation at the peak (cos = sign g), and at least (1 - |g|)^2 > 0 (the loader bounds
  // |g| by 0.999).
  float a = abs(g);
  float denom = (1.0f - a) * (1.0f - a) + 2.0f * a * (1.0f - (g > 0.0f ? cos_theta : -cos_theta));
  return k_inv_four_pi * (1.0f - g * g) / (denom * sqrt(denom));
}

// A direction drawn from hg_phase about the travel direction `dir` (unit); its density is
// hg_phase(g, dot(dir, result)). The inverse CDF in cos theta (Henyey and Greenstein 1941).
INLINE vec3 hg_sample(vec3 dir, float g, vec2 u) {
  float cos_theta;
  if (abs(g) < 1e-3f) {
    cos_theta = 1.0f - 2.0f * u.x;
  } else {
    float s = (1.0f - g * g) / (1.0f - g + 2.0f * g * u.x);
    cos_theta = (1.0f + g * g - s * s) / (2.0f * g);
  }
  cos_theta = clamp(cos_theta, -1.0f, 1.0f);
  float sin_theta = sqrt(max(0.0f, 1.0f - cos_theta * cos_theta));
  vec2 cs = cos_sin_turns(u.y);
  vec3 t;
  vec3 b;
  frame_from_normal(dir, t, b);
  return frame_to_world(vec3(cs.x * sin_theta, cs.y * sin_theta, cos_theta), t, b, dir);
}

ICVK_END
#endif
