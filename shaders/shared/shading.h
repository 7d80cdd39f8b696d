// shading.h: what the path tracer and the direct pass know about a surface point, and the
// estimators they share: next-event estimation of triangle lights and the sky, and the
// MIS-weighted emission a BSDF-sampled ray finds (Veach 1997, power heuristic).
//
// The includer defines, besides the BVH texel readers (bvh_traverse.h):
//   GpuMaterial scene_material(uint id);
//   GpuLight scene_light(uint index);
//   uvec4 scene_data_texel(uint index);  // the shading data: 3 normals per triangle in BVH leaf order
//                                        // (n0, n1, n2 as float bits), then shared/textures.h's
// `features` is a mask of k_feature_* bits; the kernels pass specialization constants, so code for
// features the scene lacks is folded away.
#ifndef ICVK_SHARED_SHADING_H
#define ICVK_SHARED_SHADING_H
#include "prelude.h"
#include "bsdf.h"
#include "bvh_traverse.h"
#include "features.h"
#include "frame.h"
#include "lights.h"
#include "ray.h"
#include "rng.h"
#include "sampling.h"
#include "textures.h"
#include "trig.h"
#include "types.h"
#ifdef ICVK_MEDIA
#include "media.h"
#endif

ICVK_BEGIN



struct Surface {
  vec3 position;
  vec3 ng;            // unit geometric normal on the side the ray came from
  vec3 ns;            // unit shading normal on that side
  uint material;
  bool front;         // the ray hit the front (emitting) face
  float select_pdf;   // probability the light sampler picks this triangle (0: not a light)
  float area;
  vec2 uv;            // texture coordinates (0 without textures)
};

// Walker's alias method: O(1) choice of light i with probability select_pdf(i), from two uniform
// 32-bit words. Integer arithmetic throughout (slot = floor(u_slot * count / 2^32)), so the host
// can compute the exact probabilities and store them as select_pdf: a float in [0, 1) with its 24
// bits would pick lights with probabilities off by up to count / 2^24.
// The includer defines GpuLight scene_light(uint i).
INLINE uint choose_light(uint count, uint u_slot, uint u_coin) {
  uint slot;
  uint low;
  umulExtended(u_slot, count, slot, low);
  GpuLight l = scene_light(slot);
  return u_coin < l.alias_threshold ? slot : l.alias_index;
}

INLINE vec3 texel_vec3(uvec4 t) { return vec3(uintBitsToFloat(t.x), uintBitsToFloat(t.y), uintBitsToFloat(t.z)); }

// The surface a closest-hit query found, seen along `dir`; with normal maps, its shading normal is
// the material's bent one.
INLINE Surface surface_at(FrameUniforms f, RayHit h, vec3 dir, uint features) {
  uint base = k_bvh_triangle_texels * h.prim;
  uvec4 a = bvh_triangle_texel(base);
  uvec4 b = bvh_triangle_texel(base + 1u);
  uvec4 c = bvh_triangle_texel(base + 2u);
  vec3 v0 = texel_vec3(a);
  vec3 e1 = texel_vec3(b) - v0;
  vec3 e2 = texel_vec3(c) - v0;
  vec3 cr = cross(e1, e2);
  float len = length(cr);
  vec3 n = cr / len;
  Surface s;
  s.front = dot(n, dir) < 0.0f;
  s.ng = s.front ? n : -n;
  // From the barycentrics rather than origin + t * dir: accurate on the surface, so the offset
  // origin of the next ray is on the right side.
  s.position = v0 + h.b1 * e1 + h.b2 * e2;
  s.ns = s.ng;
  if ((features & k_feature_normals) != 0u) {
    vec3 n0 = texel_vec3(scene_data_texel(base));
    vec3 n1 = texel_vec3(scene_data_texel(base + 1u));
    vec3 n2 = texel_vec3(scene_data_texel(base + 2u));
    vec3 ns = (1.0f - h.b1 - h.b2) * n0 + h.b1 * n1 + h.b2 * n2;
    float l = length(ns);
    ns = s.front ? ns : -ns;
    // A degenerate or back-facing interpolated normal falls back to the geometric one.
    if (l > 0.0f && dot(ns, s.ng) > 0.0f) s.ns = ns / l;
  }
  s.material = b.w;
  s.select_pdf = uintBitsToFloat(c.w);
  s.area = 0.5f * len;
  s.uv = vec2(0.0f);
  if ((features & k_feature_textures) != 0u) s.uv = surface_uv(f.surface_base, h.prim, h.b1, h.b2);
  if ((features & k_feature_normal_maps) != 0u) {
    vec4 t = surface_tangent(f.surface_base, h.prim, h.b1, h.b2);
    if (!s.front) t = vec4(-t.x, -t.y, -t.z, t.w);  // the frame flips with the normal
    vec3 bent = normal_mapped(features, scene_material(s.material), s.uv, s.ns, t);
    // A bent normal that faces away from the viewer's side is not used (it would shade the back).
    if (dot(bent, s.ng) > 0.0f) s.ns = bent;
  }
  return s;
}

INLINE vec3 uniform_hemisphere(vec2 u) {
  float z = u.x;
  float r = sqrt(max(0.0f, 1.0f - z * z));
  vec2 cs = cos_sin_turns(u.y);
  return vec3(cs.x * r, cs.y * r, z);
}

// The shading frame at s: tangent t, bitangent b, normal s.ns.
struct ShadingFrame {
  vec3 t;
  vec3 b;
  vec3 n;
};

INLINE ShadingFrame shading_frame(Surface s) {
  ShadingFrame fr;
  frame_from_normal(s.ns, fr.t, fr.b);
  fr.n = s.ns;
  return fr;
}

INLINE vec3 to_local(ShadingFrame fr, vec3 w) { return frame_to_local(w, fr.t, fr.b, fr.n); }
INLINE vec3 to_world(ShadingFrame fr, vec3 w) { return frame_to_world(w, fr.t, fr.b, fr.n); }

// Next-event estimation at surface s with BSDF bsdf seen from wo (local): one emissive-triangle
// sample (h_light: the light choice from x, y, the point on it from z, w) and one sky sample
// (u_sky), each MIS-weighted against BSDF sampling (bsdf_pdf). Counts shadow rays.
INLINE vec3 next_event(FrameUniforms f, uint features, Surface s, ShadingFrame fr, Bsdf bsdf, vec3 wo, uvec4 h_light,
                       vec2 u_sky, INOUT(uint) rays) {
  vec3 sum = vec3(0.0f);
  vec3 origin = offset_ray_origin(s.position, s.ng);
  if ((features & k_feature_lights) != 0u && f.light_count > 0u) {
    GpuLight l = scene_light(choose_light(f.light_count, h_light.x, h_light.y));
    vec3 p = sample_triangle(l.v0, l.edge1, l.edge2, vec2(rng_unit_float(h_light.z), rng_unit_float(h_light.w)));
    vec3 nl = normalize(cross(l.edge1, l.edge2));
    vec3 to = p - s.position;
    float dist2 = dot(to, to);
    // Vulkan does not promise that comparisons with NaN are false: no division by a zero distance.
    vec3 wi = to / sqrt(max(dist2, 1e-30f));
    vec3 wi_local = to_local(fr, wi);
    float cos_s = wi_local.z;
    float cos_l = -dot(nl, wi);
    if (dist2 > 0.0f && l.select_pdf > 0.0f && cos_s > 0.0f && dot(s.ng, wi) > 0.0f && cos_l > 0.0f) {
      vec3 brdf = bsdf_eval(bsdf, wo, wi_local);
      // Both ends offset off their surfaces; the light lies past t = 1, so nothing at the light counts.
      vec3 target = offset_ray_origin(p, nl);
      if (max3(brdf) > 0.0f) {
        rays += 1u;
        if (!trace_any(prepare_ray(origin, target - origin, 0.0f), 1.0f)) {
          float pdf_light = light_solid_angle_pdf(l.select_pdf, l.area, dist2, cos_l);
          float pdf_bsdf = bsdf_pdf(bsdf, wo, wi_local);
#ifdef ICVK_MEDIA
          if ((features & k_feature_media) != 0u)
            brdf *= media_transmittance(features, origin, wi, distance(origin, target), media_seed(h_light.x, h_light.w));
#endif
          sum += brdf * l.emission * (cos_s * power_heuristic(pdf_light, pdf_bsdf) / pdf_light);
        }
      }
    }
  }
  if ((features & k_feature_sky) != 0u) {
    vec3 local = uniform_hemisphere(u_sky);
    vec3 wi = to_world(fr, local);
    float cos_s = local.z;
    if (cos_s > 0.0f && dot(s.ng, wi) > 0.0f) {
      vec3 brdf = bsdf_eval(bsdf, wo, local);
      if (max3(brdf) > 0.0f) {
        rays += 1u;
        if (!trace_any(prepare_ray(origin, wi, 0.0f), k_ray_far)) {
          float pdf_bsdf = bsdf_pdf(bsdf, wo, local);
#ifdef ICVK_MEDIA
          if ((features & k_feature_media) != 0u)
            brdf *= media_transmittance(features, origin, wi, k_ray_far, media_seed(h_light.y, h_light.z));
#endif
          sum += brdf * f.sky_radiance * (cos_s * power_heuristic(k_sky_sample_pdf, pdf_bsdf) / k_sky_sample_pdf);
        }
      }
    }
  }
  return sum;
}

// The material at surface s: the table's, times its textures at s.uv.
INLINE GpuMaterial surface_material(uint features, Surface s) {
  return textured_material(features, scene_material(s.material), s.uv);
}

// Emission found at surface s by a unit-direction ray `dir` of length t from a BSDF sample of
// density bsdf_pdf (0: a camera ray, which no light sampler could have produced, so weight 1).
// A light next-event estimation never picks (select_pdf 0) gets the whole weight.
INLINE vec3 emission_found(uint features, Surface s, GpuMaterial m, vec3 dir, float t, float bsdf_pdf) {
  if ((features & k_feature_lights) == 0u || !s.front) return vec3(0.0f);
  if (bsdf_pdf <= 0.0f || s.select_pdf <= 0.0f) return m.emission;
  float pdf_light = light_solid_angle_pdf(s.select_pdf, s.area, t * t, -dot(dir, s.ng));
  return m.emission * power_heuristic(bsdf_pdf, pdf_light);
}

// Sky radiance found by an escaped ray (bsdf_pdf as above).
INLINE vec3 sky_found(FrameUniforms f, uint features, float bsdf_pdf) {
  if ((features & k_feature_sky) == 0u) return vec3(0.0f);
  if (bsdf_pdf <= 0.0f) return f.sky_radiance;
  return f.sky_radiance * power_heuristic(bsdf_pdf, k_sky_sample_pdf);
}

ICVK_END
#endif
