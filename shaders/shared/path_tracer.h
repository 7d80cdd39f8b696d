// path_tracer.h: one sample of the reference path tracer and of the direct pass, the same code on
// the GPU (shaders/passes/pathtrace.comp, direct.comp) and the CPU (src/render/cpu_renderer.cpp).
//
// Every lobe of shared/bsdf.h; at every vertex next-event estimation (shading.h) plus a
// BSDF-sampled continuation whose emission or sky is MIS-weighted; Russian roulette from
// rr_start_depth. A contribution that reaches the camera after b bounces counts only when b <= max_depth;
// b <= 1 is "direct" (emission seen directly, and light after one bounce), the rest "indirect".
//
// Random numbers: rng_hash(pixel index, dimension, sample index, seed); dimension 0 is the pixel
// jitter, 1 + 3d .. 3 + 3d the light, sky, continuation and roulette choices at vertex d (the
// roulette word's second component picks the BSDF lobe).
#ifndef ICVK_SHARED_PATH_TRACER_H
#define ICVK_SHARED_PATH_TRACER_H
#include "prelude.h"
#include "camera.h"
#include "pixel_tiles.h"
#include "shading.h"
#ifdef ICVK_MEDIA
#include "media_shading.h"
#endif

ICVK_BEGIN

struct PathSample {
  vec3 color;
  vec3 direct;        // the part of color after at most one bounce
  vec3 indirect;      // the rest (kept apart so the irradiance cache need not subtract)
  float first_hit_t;  // length of the path's first segment (k_ray_far when it escaped)
  uint rays;
#ifdef ICVK_MEDIA
  vec3 volume;        // the part of color whose first vertex scattered in a medium (the volume AOV)
  bool first_in_medium;  // the path's first flight scattered in a medium
  vec3 first_hit_ng;     // the unit normal (either side) of the first segment's surface (when it hit one)
  // In: the first flight only attenuates (k_sample_transmit_first): the volumetric radiance cache
  // serves the light scattered along it (shared/volume_cache.h), the path tracer the rest.
  bool transmit_first;
#endif
#ifdef ICVK_LIGHT_STRATA
  // In: the first vertex's light sample (x < 0: the path's own random numbers). A record's gather
  // stratifies it across its strata (shared/ic_gather.h ic_light_point).
  vec2 first_light;
#endif
};

INLINE PathSample empty_path_sample() {
  PathSample ps;
  ps.color = vec3(0.0f);
  ps.direct = vec3(0.0f);
  ps.indirect = vec3(0.0f);
  ps.first_hit_t = k_ray_far;
  ps.rays = 0u;
#ifdef ICVK_MEDIA
  ps.volume = vec3(0.0f);
  ps.first_in_medium = false;
  ps.first_hit_ng = vec3(0.0f);
  ps.transmit_first = false;
#endif
#ifdef ICVK_LIGHT_STRATA
  ps.first_light = vec2(-1.0f);
#endif
  return ps;
}

#ifdef ICVK_MEDIA
// The unit normal of the triangle a closest-hit query found (either side).
INLINE vec3 hit_geometric_normal(RayHit h) {
  uint base = k_bvh_triangle_texels * h.prim;
  vec3 v0 = texel_vec3(bvh_triangle_texel(base));
  return normalize(cross(texel_vec3(bvh_triangle_texel(base + 1u)) - v0, texel_vec3(bvh_triangle_texel(base + 2u)) - v0));
}
#endif

INLINE vec4 rng_vec4(uvec4 h) {
  return vec4(rng_unit_float(h.x), rng_unit_float(h.y), rng_unit_float(h.z), rng_unit_float(h.w));
}

INLINE void add_contribution(INOUT(PathSample) ps, vec3 c, uint bounces) {
  ps.color += c;
  if (bounces <= 1u)
    ps.direct += c;
  else
    ps.indirect += c;
}

#ifdef ICVK_LIGHT_STRATA
// Light-sample words that carry the point u in [0, 1)^2: u.x picks the light slot (choose_light:
// floor(u.x count)) and, what is left of it, the point's first coordinate; u.y the second. The
// alias coin stays the path's own (h.y).
INLINE uvec4 stratified_light_words(uvec4 h, vec2 u, uint count) {
  float scaled = u.x * float(max(count, 1u));
  uint slot_bits = uint(min(u.x, 0.99999994f) * 4294967040.0f);
  uint first = uint(min(scaled - floor(scaled), 0.99999994f) * 16777216.0f) << 8u;
  uint second = uint(min(u.y, 0.99999994f) * 16777216.0f) << 8u;
  return uvec4(slot_bits, h.y, first, second);
}
#endif

// Follows a path from `origin` along unit `dir`. bsdf_pdf is the density the first ray was
// sampled with (0 for a camera ray); `bounces` the diffuse bounces before it.
INLINE void continue_path(FrameUniforms f, uint features, uint stream, uint sample_index, vec3 origin, vec3 dir,
                          vec3 throughput, float bsdf_pdf, uint first_bounce, INOUT(PathSample) ps) {
#ifdef ICVK_MEDIA
  bool from_medium = false;  // the current ray was sampled from a phase function
  // Hero-channel MIS over the path's free flights (shared/media.h): every distance is sampled in
  // channel `hero`, and channel_pdf holds prod_segments pdf_k / pdf_hero (rescaled to max 1), so
  // that throughput stays f / mean_k(prod pdf_k), at most 3 times the path's albedo product.
  uint hero = hero_channel(rng_unit_float(rng_hash(stream, 3u + 3u * first_bounce, sample_index, f.seed).z));
  vec3 channel_pdf = vec3(1.0f);
#endif
  for (uint depth = first_bounce;; ++depth) {
    RayHit hit;
    ps.rays += 1u;
    bool found = trace_closest(prepare_ray(origin, dir, 0.0f), k_ray_far, hit);
    if (depth == first_bounce && found) ps.first_hit_t = hit.t;
#ifdef ICVK_MEDIA
    if (depth == first_bounce && found) ps.first_hit_ng = hit_geometric_normal(hit);
    if ((features & k_feature_media) != 0u) {
      // The free flight to the surface: it may scatter first (shared/media.h). Its numbers come
      // from the roulette word's free component w of this depth (z of the first depth chose the
      // hero channel).
      uvec4 h_flight = rng_hash(stream, 3u + 3u * depth, sample_index, f.seed);
      if (depth == first_bounce && ps.transmit_first) {
        throughput *= media_transmittance(features, origin, dir, found ? hit.t : k_ray_far, h_flight.w);
      } else {
        MediumEvent ev = media_sample(features, origin, dir, found ? hit.t : k_ray_far, hero, h_flight.w);
        float pdf_hero = channel_of(ev.pdf, hero);
        float mean_before = channel_pdf.x + channel_pdf.y + channel_pdf.z;
        channel_pdf *= ev.pdf / pdf_hero;
        float mean_after = channel_pdf.x + channel_pdf.y + channel_pdf.z;
        throughput *= mean_after > 0.0f ? ev.f * (mean_before / (pdf_hero * mean_after)) : vec3(0.0f);
        channel_pdf /= max(channel_pdf.x, max(channel_pdf.y, channel_pdf.z));
        if (ev.scattered) {
          if (depth == first_bounce) ps.first_in_medium = true;
          if (depth >= f.max_depth) break;
          vec3 p = origin + ev.t * dir;
          float g = scene_medium(ev.medium).g;
          uvec4 h_light = rng_hash(stream, 1u + 3u * depth, sample_index, f.seed);
          vec4 u_other = rng_vec4(rng_hash(stream, 2u + 3u * depth, sample_index, f.seed));
          add_contribution(ps, throughput * medium_next_event(f, features, p, dir, g, h_light, vec2(u_other.x, u_other.y), ps.rays),
                           depth + 1u);
          // The phase function is sampled exactly: its weight is 1 (sigma_s is in ev.f).
          vec3 wi = hg_sample(dir, g, vec2(u_other.z, u_other.w));
          float phase_pdf = hg_phase(g, dot(dir, wi));
          if (depth + 1u >= f.rr_start_depth) {
            float q = min(max(throughput.x, max(throughput.y, throughput.z)), 0.95f);
            if (!(rng_unit_float(h_flight.x) < q)) break;
            throughput /= q;
          }
          origin = p;
          dir = wi;
          bsdf_pdf = phase_pdf;
          from_medium = true;
          continue;
        }
      }
    }
#endif
    if (!found) {
#ifdef ICVK_MEDIA
      // After a scattering in a medium the sky competes with medium_next_event's sphere sample.
      if (from_medium) {
        add_contribution(ps, throughput * sky_found_from_medium(f, features, bsdf_pdf), depth);
        break;
      }
#endif
      add_contribution(ps, throughput * sky_found(f, features, bsdf_pdf), depth);
      break;
    }
    Surface s = surface_at(f, hit, dir, features);
    GpuMaterial m = surface_material(features, s);
    add_contribution(ps, throughput * emission_found(features, s, m, dir, hit.t, bsdf_pdf), depth);
    if (depth >= f.max_depth) break;

    uvec4 h_light = rng_hash(stream, 1u + 3u * depth, sample_index, f.seed);
    vec4 u_other = rng_vec4(rng_hash(stream, 2u + 3u * depth, sample_index, f.seed));
    uvec4 h_rr = rng_hash(stream, 3u + 3u * depth, sample_index, f.seed);
#ifdef ICVK_LIGHT_STRATA
    if (depth == first_bounce && ps.first_light.x >= 0.0f) {
      h_light = stratified_light_words(h_light, ps.first_light, f.light_count);
      u_other.x = ps.first_light.x;
      u_other.y = ps.first_light.y;
    }
#endif
    ShadingFrame fr = shading_frame(s);
    Bsdf bsdf = material_bsdf(features, m);
    vec3 wo = to_local(fr, -dir);
    vec3 nee = next_event(f, features, s, fr, bsdf, wo, h_light, vec2(u_other.x, u_other.y), ps.rays);
    add_contribution(ps, throughput * nee, depth + 1u);

    BsdfSample bs = bsdf_sample(bsdf, wo, vec3(rng_unit_float(h_rr.y), u_other.z, u_other.w));
    vec3 wi = to_world(fr, bs.wi);
    // A shading normal may send the sample below the geometric surface: end the path there
    // rather than leak light through the surface.
    if (dot(wi, s.ng) <= 0.0f || !(bs.pdf > 0.0f)) break;
    throughput *= bs.weight;  // Lambert: f * cos / pdf = (albedo / pi) * cos / (cos / pi) = albedo
    bsdf_pdf = bs.pdf;
    if (depth + 1u >= f.rr_start_depth) {
      float q = min(max(throughput.x, max(throughput.y, throughput.z)), 0.95f);
      float u_rr = rng_unit_float(h_rr.x);
      if (!(u_rr < q)) break;
      throughput /= q;
    }
    origin = offset_ray_origin(s.position, s.ng);
    dir = wi;
#ifdef ICVK_MEDIA
    from_medium = false;
#endif
  }
}

// One path-traced sample of pixel (x, y): a camera ray jittered over the pixel (or through its
// centre, the point the G-buffer and so the cache see, with f.pixel_centres), then continue_path.
// With media, SamplePush flags too: k_sample_transmit_first leaves the light the camera ray's first
// flight scatters to the volumetric radiance cache (ps.volume stays 0). Two definitions, so that a
// kernel without media keeps its SPIR-V to the byte.
#ifdef ICVK_MEDIA
INLINE PathSample media_path_sample(FrameUniforms f, uint features, uint flags, uint x, uint y, uint sample_index) {
#else
INLINE PathSample path_trace_sample(FrameUniforms f, uint features, uint x, uint y, uint sample_index) {
#endif
  uint stream = y * f.width + x;
  vec4 u = rng_vec4(rng_hash(stream, 0u, sample_index, f.seed));
  if (f.pixel_centres != 0u) u = vec4(0.5f, 0.5f, u.z, u.w);
  vec3 dir = camera_direction(f, float(x) + u.x, float(y) + u.y);
  PathSample ps = empty_path_sample();
#ifdef ICVK_MEDIA
  ps.transmit_first = (flags & k_sample_transmit_first) != 0u;
#endif
  continue_path(f, features, stream, sample_index, f.cam_position, dir, vec3(1.0f), 0.0f, 0u, ps);
#ifdef ICVK_MEDIA
  if (ps.first_in_medium) ps.volume = ps.color;
#endif
  return ps;
}
#ifdef ICVK_MEDIA
INLINE PathSample path_trace_sample(FrameUniforms f, uint features, uint x, uint y, uint sample_index) {
  return media_path_sample(f, features, 0u, x, y, sample_index);
}
#endif

// The G-buffer of pixel (x, y): the surface through the pixel centre.
struct GBufferTexel {
  vec4 position_depth;   // xyz position, w distance along the camera ray (k_ray_far on a miss)
  vec4 normal_material;  // xyz shading normal facing the camera, w material id (bits; k_no_hit on a miss)
  vec4 geometry_cone;    // xyz geometric normal facing the camera, w ray-cone width at the hit
  vec4 albedo_emission;  // xyz the Lambert part the cache serves (bsdf_lambert_part), w luminance of the
                         // emission seen (front faces only)
  vec4 surface;          // xy the UV (with textures: the direct pass samples the material there)
};

INLINE GBufferTexel primary_gbuffer(FrameUniforms f, uint features, uint x, uint y) {
  vec3 dir = camera_direction(f, float(x) + 0.5f, float(y) + 0.5f);
  GBufferTexel g;
  RayHit hit;
  if (!trace_closest(prepare_ray(f.cam_position, dir, 0.0f), k_ray_far, hit)) {
    g.position_depth = vec4(0.0f, 0.0f, 0.0f, k_ray_far);
    g.normal_material = vec4(0.0f, 0.0f, 0.0f, uintBitsToFloat(k_no_hit));
    g.geometry_cone = vec4(0.0f);
    g.albedo_emission = vec4(0.0f);
    g.surface = vec4(0.0f);
    return g;
  }
  Surface s = surface_at(f, hit, dir, features);
  GpuMaterial m = surface_material(features, s);
  g.position_depth = vec4(s.position, hit.t);
  g.normal_material = vec4(s.ns, uintBitsToFloat(s.material));
  g.geometry_cone = vec4(s.ng, camera_cone_width(f, hit.t));
  vec3 wo = to_local(shading_frame(s), -dir);
  g.albedo_emission = vec4(bsdf_lambert_part(material_bsdf(features, m), wo), s.front ? luminance(m.emission) : 0.0f);
  g.surface = vec4(s.uv.x, s.uv.y, 0.0f, 0.0f);
  return g;
}

// One sample of direct lighting at the G-buffer surface of pixel (x, y): emission seen, plus
// next-event estimation and one BSDF-sampled ray, MIS-combined (the light after one bounce).
// With k_sample_glossy_indirect (and a glossy lobe in the scene) the BSDF-sampled ray goes on as a
// full path, and the light it brings after further bounces counts with the weight of the BSDF less
// its Lambertian part: (f - k albedo / pi) cos / pdf. It lands in `indirect`.
INLINE PathSample direct_sample(FrameUniforms f, uint features, uint flags, uint x, uint y, uint sample_index,
                                GBufferTexel g) {
  PathSample ps = empty_path_sample();
  uint material = floatBitsToUint(g.normal_material.w);
  if (material == k_no_hit) {
    add_contribution(ps, sky_found(f, features, 0.0f), 0u);
    return ps;
  }
  GpuMaterial m = textured_material(features, scene_material(material), vec2(g.surface.x, g.surface.y));
  if (g.albedo_emission.w > 0.0f) add_contribution(ps, m.emission, 0u);
  Surface s;
  s.position = vec3(g.position_depth.x, g.position_depth.y, g.position_depth.z);
  s.ns = vec3(g.normal_material.x, g.normal_material.y, g.normal_material.z);
  s.ng = vec3(g.geometry_cone.x, g.geometry_cone.y, g.geometry_cone.z);
  s.material = material;
  s.front = true;
  s.select_pdf = 0.0f;
  s.area = 0.0f;
  s.uv = vec2(g.surface.x, g.surface.y);
  uint stream = y * f.width + x;
  ShadingFrame fr = shading_frame(s);
  Bsdf bsdf = material_bsdf(features, m);
  vec3 wo = to_local(fr, -camera_direction(f, float(x) + 0.5f, float(y) + 0.5f));
  uvec4 h_light = rng_hash(stream, 1u, sample_index, f.seed);
  vec4 u_other = rng_vec4(rng_hash(stream, 2u, sample_index, f.seed));
  uvec4 h_lobe = rng_hash(stream, 3u, sample_index, f.seed);
  add_contribution(ps, next_event(f, features, s, fr, bsdf, wo, h_light, vec2(u_other.x, u_other.y), ps.rays), 1u);
  BsdfSample bs = bsdf_sample(bsdf, wo, vec3(rng_unit_float(h_lobe.y), u_other.z, u_other.w));
  vec3 wi = to_world(fr, bs.wi);
  if (dot(wi, s.ng) <= 0.0f || !(bs.pdf > 0.0f)) return ps;
  bool rest = (features & k_feature_glossy) != 0u && (flags & k_sample_glossy_indirect) != 0u &&
              bsdf.type != k_material_diffuse;
  FrameUniforms pf = f;
  pf.max_depth = rest ? f.max_depth : 1u;
  pf.rr_start_depth = rest ? f.rr_start_depth : 1000u;
  PathSample cont = empty_path_sample();
  // Without the rest, the path starts with the BSDF weight as before; with it, at 1 and each part
  // takes its own weight afterwards (the contributions are linear in the start).
  continue_path(pf, features, stream, sample_index, offset_ray_origin(s.position, s.ng), wi,
                rest ? vec3(1.0f) : bs.weight, bs.pdf, 1u, cont);
  ps.rays += cont.rays;
  if (!rest) {
    add_contribution(ps, cont.direct, 1u);
  } else {
    add_contribution(ps, bs.weight * cont.direct, 1u);
    vec3 rest_weight = bs.weight - bsdf_lambert_part(bsdf, wo) * (bs.wi.z * k_inv_pi / bs.pdf);
    add_contribution(ps, rest_weight * cont.indirect, 2u);
  }
  return ps;
}

ICVK_END
#endif
