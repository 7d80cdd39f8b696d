// media.h: homogeneous participating media along a ray: where a ray is inside a medium, its
// transmittance (Beer-Lambert), free-flight distance sampling, and the Henyey-Greenstein phase
// function. docs/media.md has the estimators and why they are unbiased.
//
// Compiled only into kernels that define ICVK_MEDIA (passes/pathtrace_media.comp) and into the
// CPU twin (render/cpu_shading.h), so that a scene without media runs the SPIR-V it ran before.
// The includer defines:
//   GpuMedium scene_medium(uint i);  uint scene_medium_count();
// Media do not overlap (the scene loader refuses it), so along a ray the media intervals follow
// one another and the coefficients are piecewise constant.
#ifndef ICVK_SHARED_MEDIA_H
#define ICVK_SHARED_MEDIA_H
#include "prelude.h"
#include "frame.h"
#include "ray.h"
#include "trig.h"
#include "types.h"

ICVK_BEGIN

const uint k_medium_box = 0u;
const uint k_medium_everywhere = 1u;
const uint k_max_media = 8u;
const uint k_no_medium = 0xffffffffu;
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

// Optical depth per channel of the segment [0, t_max] of a ray (unit dir).
INLINE vec3 media_optical_depth(vec3 origin, vec3 dir, float t_max) {
  vec3 tau = vec3(0.0f);
  uint count = scene_medium_count();
  for (uint i = 0u; i < count; ++i) {
    GpuMedium m = scene_medium(i);
    vec2 span = medium_interval(m, origin, dir, t_max);
    if (span.y > span.x) tau += medium_sigma_t(m) * (span.y - span.x);
  }
  return tau;
}

// Beer-Lambert transmittance of the segment [0, t_max] (unit dir).
INLINE vec3 media_transmittance(vec3 origin, vec3 dir, float t_max) {
  vec3 tau = media_optical_depth(origin, dir, t_max);
  return vec3(exp(-tau.x), exp(-tau.y), exp(-tau.z));
}

INLINE float channel_of(vec3 v, uint c) { return c == 0u ? v.x : (c == 1u ? v.y : v.z); }

// A free flight along a ray segment: where it scatters (or that it passed the whole segment),
// its value per channel and its density per channel, had channel k been the one sampled.
struct MediumEvent {
  bool scattered;
  float t;        // the scattering distance (scattered only)
  uint medium;    // the medium it scattered in (scattered only)
  vec3 f;         // scattered: T(t) sigma_s(t); passed: T(t_max)
  vec3 pdf;       // scattered: sigma_t(t) T(t), per channel; passed: T(t_max)
};

// Samples the free-flight distance along [0, t_max] (unit dir) in channel `hero`, exactly, by
// inverting its piecewise-linear optical depth (u_distance). For a homogeneous medium the
// majorant is sigma_t itself, so delta tracking would make no null collisions: this is it, in
// closed form. Colour: the caller weights f by one-sample MIS over the channels (f / mean of pdf
// for one segment; continue_path keeps the product over a path's segments, hero wavelength
// sampling after Wilkie et al. 2014), which is unbiased in every channel and bounds the weight.
INLINE MediumEvent media_sample(vec3 origin, vec3 dir, float t_max, uint hero, float u_distance) {
  MediumEvent ev;
  ev.scattered = false;
  ev.t = t_max;
  ev.medium = k_no_medium;
  float target = -log(1.0f - u_distance);  // the optical depth in the hero channel to scatter at
  vec3 tau = vec3(0.0f);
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
    vec3 sigma_t = medium_sigma_t(m);
    float sh = channel_of(sigma_t, hero);
    float left = target - channel_of(tau, hero);
    if (sh * (next_span.y - next_span.x) > left) {
      float t = next_span.x + left / sh;
      tau += sigma_t * (t - next_span.x);
      vec3 tr = vec3(exp(-tau.x), exp(-tau.y), exp(-tau.z));
      ev.scattered = true;
      ev.t = t;
      ev.medium = next;
      ev.f = tr * m.sigma_s;
      ev.pdf = tr * sigma_t;
      return ev;
    }
    tau += sigma_t * (next_span.y - next_span.x);
    cursor = next_span.y;
  }
  vec3 tr = vec3(exp(-tau.x), exp(-tau.y), exp(-tau.z));
  ev.f = tr;
  ev.pdf = tr;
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
  float denom = 1.0f + g * g - 2.0f * g * cos_theta;
  return k_inv_four_pi * (1.0f - g * g) / (denom * sqrt(max(denom, 1e-30f)));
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
