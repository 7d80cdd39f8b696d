// media_shading.h: next-event estimation at a scattering point in a medium, the medium's twin of
// shading.h's next_event: one emissive-triangle sample and one sky sample, each attenuated by the
// media's transmittance to the light and MIS-weighted (power heuristic) against sampling the
// phase function, which continue_path (path_tracer.h) does for the path's next ray.
// Only with ICVK_MEDIA (shared/media.h says why).
#ifndef ICVK_SHARED_MEDIA_SHADING_H
#define ICVK_SHARED_MEDIA_SHADING_H
#include "prelude.h"
#include "media.h"
#include "shading.h"

ICVK_BEGIN

// The sky is sampled uniformly over the sphere from a point in a medium.
const float k_sky_sphere_pdf = 0.07957747154594767f;  // 1 / (4 pi)

INLINE vec3 uniform_sphere(vec2 u) {
  float z = 1.0f - 2.0f * u.x;
  float r = sqrt(max(0.0f, 1.0f - z * z));
  vec2 cs = cos_sin_turns(u.y);
  return vec3(cs.x * r, cs.y * r, z);
}

// A point of an emissive triangle for next-event estimation from p: the light, its unit normal,
// the target just off its surface, the segment to it (to, unit wi, squared length) and the
// light's cosine towards p.
struct LightPoint {
  GpuLight light;
  vec3 normal;
  vec3 target;
  vec3 to;
  vec3 wi;
  float dist2;
  float cos_l;
};
// The same light point seen from another point p.
INLINE LightPoint light_point_seen_from(LightPoint lp, vec3 p) {
  lp.to = lp.target - p;
  lp.dist2 = dot(lp.to, lp.to);
  lp.wi = lp.to / sqrt(max(lp.dist2, 1e-30f));
  lp.cos_l = -dot(lp.normal, lp.wi);
  return lp;
}
INLINE LightPoint sample_light_point(FrameUniforms f, vec3 p, uvec4 h_light) {
  LightPoint lp;
  lp.light = scene_light(choose_light(f.light_count, h_light.x, h_light.y));
  vec3 q = sample_triangle(lp.light.v0, lp.light.edge1, lp.light.edge2,
                           vec2(rng_unit_float(h_light.z), rng_unit_float(h_light.w)));
  lp.normal = normalize(cross(lp.light.edge1, lp.light.edge2));
  lp.target = offset_ray_origin(q, lp.normal);
  return light_point_seen_from(lp, p);
}
// The point can light p: not at it, a light that can be chosen, facing p.
INLINE bool light_point_usable(LightPoint lp) { return lp.dist2 > 0.0f && lp.light.select_pdf > 0.0f && lp.cos_l > 0.0f; }

// Light reaching point p (in a medium of asymmetry g) and scattered back along the path that
// arrived travelling along `dir`: phase * T * L_e / pdf, MIS-weighted. Counts shadow rays.
INLINE vec3 medium_next_event(FrameUniforms f, uint features, vec3 p, vec3 dir, float g, uvec4 h_light, vec2 u_sky,
                              INOUT(uint) rays) {
  vec3 sum = vec3(0.0f);
  if ((features & k_feature_lights) != 0u && f.light_count > 0u) {
    LightPoint lp = sample_light_point(f, p, h_light);
    if (light_point_usable(lp)) {
      rays += 1u;
      if (!trace_any(prepare_ray(p, lp.to, 0.0f), 1.0f)) {
        float phase = hg_phase(g, dot(dir, lp.wi));
        float pdf_light = light_solid_angle_pdf(lp.light.select_pdf, lp.light.area, lp.dist2, lp.cos_l);
        vec3 tr = media_transmittance(features, p, lp.wi, sqrt(lp.dist2), media_seed(h_light.x, h_light.w));
        sum += tr * lp.light.emission * (phase * power_heuristic(pdf_light, phase) / pdf_light);
      }
    }
  }
  if ((features & k_feature_sky) != 0u) {
    vec3 wi = uniform_sphere(u_sky);
    rays += 1u;
    if (!trace_any(prepare_ray(p, wi, 0.0f), k_ray_far)) {
      float phase = hg_phase(g, dot(dir, wi));
      vec3 tr = media_transmittance(features, p, wi, k_ray_far, media_seed(h_light.y, h_light.z));
      sum += tr * f.sky_radiance * (phase * power_heuristic(k_sky_sphere_pdf, phase) / k_sky_sphere_pdf);
    }
  }
  return sum;
}

// Sky radiance found by a ray that escaped after a phase-function sample of density phase_pdf,
// MIS-weighted against medium_next_event's sphere sample.
INLINE vec3 sky_found_from_medium(FrameUniforms f, uint features, float phase_pdf) {
  if ((features & k_feature_sky) == 0u) return vec3(0.0f);
  return f.sky_radiance * power_heuristic(phase_pdf, k_sky_sphere_pdf);
}

ICVK_END
#endif
