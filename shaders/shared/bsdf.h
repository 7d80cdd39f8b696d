// bsdf.h: the one BSDF layer. Every pass that reflects light (path tracer, direct pass, next-event
// estimation, the cache's gather paths, the G-buffer's diffuse weight) calls these, on the GPU and
// on the CPU; docs/materials.md gives the formulas and conventions.
//
// All directions are in the shading frame (z along the shading normal) and point away from the
// surface: wo towards the viewer, wi towards the light. bsdf_eval returns f(wo, wi) without the
// cosine; bsdf_sample returns f cos / pdf as its weight.
//
// Lobes (GpuMaterial.flags & k_material_type_mask):
//   diffuse    Lambert, albedo / pi.
//   conductor  GGX microfacets (Walter et al. 2007), alpha = roughness^2; Schlick Fresnel with F0
//              per channel (specular); Smith height-correlated masking-shadowing
//              G2 = 1 / (1 + Lambda(wo) + Lambda(wi)) (Heitz 2014); sampled from the visible
//              normals (Heitz 2018), so the weight is F G2 / G1(wo).
//   plastic    glTF 2.0 metallic-roughness (specification, appendix B), with KHR_materials_specular:
//                (1 - m) [c(wo) c(wi) albedo / pi + w Fd(v.h) S] + m Fm(v.h) S,
//              S = D G2 / (4 cos_o cos_i) the GGX specular term, Fd(x) = f0 + (1 - f0) (1 - x)^5
//              with f0 = specular (the host stores min(0.04 colour, 1)), Fm the same with
//              f0 = albedo; sampled as a mixture of the visible-normal and cosine densities.
//              One change from appendix B: the base is weighted by c(w) = 1 - w max(Fd(cos w)) at
//              both ends, not by 1 - w max(Fd(v.h)). Appendix B's weight lets a white plastic reflect
//              up to 1.7 times the light it receives at grazing incidence (tests/core/bsdf_test.cpp
//              measured it); this one is reciprocal and reflects at most 1 (docs/materials.md).
//   phong      modified Phong (Lafortune & Willems 1994), energy-conserving for kd + ks <= 1:
//                albedo / pi + specular (n + 2) / (2 pi) max(0, r.wi)^n,  r = mirror of wo;
//              sampled as a mixture of cosine and the (n + 1) / (2 pi) cos^n lobe around r.
// `features` gates each glossy lobe (k_feature_conductor/plastic/phong): the kernels pass
// specialization constants, so a lobe no triangle uses is folded away and a diffuse scene's kernels
// carry only the Lambert code.
#ifndef ICVK_SHARED_BSDF_H
#define ICVK_SHARED_BSDF_H
#include "prelude.h"
#include "features.h"
#include "lights.h"
#include "sampling.h"
#include "trig.h"
#include "types.h"

ICVK_BEGIN

const uint k_material_diffuse = 0u;
const uint k_material_conductor = 1u;
const uint k_material_plastic = 2u;
const uint k_material_phong = 3u;
const uint k_material_type_mask = 0xffu;

// The smallest GGX alpha evaluated: below it the lobe is a near-delta that float cannot resolve
// (D overflows); roughness 0 renders as roughness 0.0316.
const float k_min_ggx_alpha = 1e-3f;

// What the lobes need of a material, resolved once per shading point.
struct Bsdf {
  uint type;
  vec3 albedo;      // Lambert reflectance, glTF base colour, Phong kd
  vec3 specular;    // conductor F0, plastic dielectric f0, Phong ks
  float alpha;      // GGX alpha (conductor, plastic); Phong exponent n
  float metallic;   // plastic
  float weight;     // plastic: KHR_materials_specular specularFactor
};

struct BsdfSample {
  vec3 wi;       // local frame
  vec3 weight;   // f cos / pdf
  float pdf;     // solid-angle density of the whole sampler (0: no sample)
};

INLINE uint bsdf_enabled_type(uint features, uint type) {
  if (type == k_material_conductor && (features & k_feature_conductor) != 0u) return k_material_conductor;
  if (type == k_material_plastic && (features & k_feature_plastic) != 0u) return k_material_plastic;
  if (type == k_material_phong && (features & k_feature_phong) != 0u) return k_material_phong;
  return k_material_diffuse;
}

INLINE Bsdf material_bsdf(uint features, GpuMaterial m) {
  Bsdf b;
  b.type = bsdf_enabled_type(features, m.flags & k_material_type_mask);
  b.albedo = m.albedo;
  b.specular = m.specular;
  b.alpha = b.type == k_material_phong ? m.exponent : max(m.roughness * m.roughness, k_min_ggx_alpha);
  b.metallic = m.metallic;
  b.weight = m.specular_weight;
  return b;
}

INLINE float max3(vec3 v) { return max(v.x, max(v.y, v.z)); }

INLINE vec3 schlick_fresnel(vec3 f0, float cos_theta) {
  float c = clamp(1.0f - cos_theta, 0.0f, 1.0f);
  float c2 = c * c;
  return f0 + (vec3(1.0f) - f0) * (c2 * c2 * c);
}

// GGX normal distribution D(h) for a unit half vector in the local frame.
INLINE float ggx_d(float alpha, float cos_h) {
  float a2 = alpha * alpha;
  float d = cos_h * cos_h * (a2 - 1.0f) + 1.0f;
  return a2 / (k_pi * d * d);
}

// Smith's Lambda for GGX at a direction of cosine z (> 0).
INLINE float ggx_lambda(float alpha, float z) {
  float z2 = z * z;
  float tan2 = max(0.0f, 1.0f - z2) / z2;
  return 0.5f * (sqrt(1.0f + alpha * alpha * tan2) - 1.0f);
}

// D G2 / (4 cos_o cos_i): the GGX specular term without Fresnel (both cosines > 0).
INLINE float ggx_specular(float alpha, vec3 wo, vec3 wi, vec3 h) {
  float g2 = 1.0f / (1.0f + ggx_lambda(alpha, wo.z) + ggx_lambda(alpha, wi.z));
  return ggx_d(alpha, h.z) * g2 / (4.0f * wo.z * wi.z);
}

// Density of a direction wi under visible-normal sampling from wo: G1(wo) D(h) / (4 cos_o).
INLINE float ggx_vndf_pdf(float alpha, vec3 wo, vec3 h) {
  float g1 = 1.0f / (1.0f + ggx_lambda(alpha, wo.z));
  return g1 * ggx_d(alpha, h.z) / (4.0f * wo.z);
}

// A visible normal of the GGX surface seen from wo (Heitz 2018, "Sampling the GGX Distribution of
// Visible Normals", JCGT 7(4)): stretch wo, sample the projected hemisphere, unstretch.
INLINE vec3 ggx_sample_vndf(float alpha, vec3 wo, vec2 u) {
  vec3 vh = normalize(vec3(alpha * wo.x, alpha * wo.y, wo.z));
  float lensq = vh.x * vh.x + vh.y * vh.y;
  vec3 t1 = lensq > 0.0f ? vec3(-vh.y, vh.x, 0.0f) / sqrt(lensq) : vec3(1.0f, 0.0f, 0.0f);
  vec3 t2 = cross(vh, t1);
  float r = sqrt(u.x);
  vec2 cs = cos_sin_turns(u.y);
  float p1 = r * cs.x;
  float p2 = r * cs.y;
  float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * sqrt(max(0.0f, 1.0f - p1 * p1)) + s * p2;
  vec3 nh = p1 * t1 + p2 * t2 + sqrt(max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
  return normalize(vec3(alpha * nh.x, alpha * nh.y, max(0.0f, nh.z)));
}

INLINE vec3 reflect_about(vec3 w, vec3 h) { return 2.0f * dot(w, h) * h - w; }

// Plastic: the weight c of the Lambertian base at one end, 1 less the layer's Fresnel there.
INLINE float plastic_base_weight(Bsdf b, float cos_theta) {
  return 1.0f - b.weight * max3(schlick_fresnel(b.specular, max(cos_theta, 0.0f)));
}

// Plastic: the chance of sampling the specular lobe, from wo only (so sample and pdf agree).
INLINE float plastic_specular_chance(Bsdf b, vec3 wo) {
  float fd = b.weight * max3(schlick_fresnel(b.specular, wo.z));
  float spec = b.metallic + (1.0f - b.metallic) * fd;
  float diff = (1.0f - b.metallic) * (1.0f - fd) * luminance(b.albedo);
  return spec + diff > 0.0f ? spec / (spec + diff) : 0.0f;
}

INLINE float phong_specular_chance(Bsdf b) {
  float ks = luminance(b.specular);
  float kd = luminance(b.albedo);
  return ks + kd > 0.0f ? ks / (ks + kd) : 0.0f;
}

// The chance bsdf_sample draws wi from the specular lobe (1: only that lobe, 0: only the cosine
// lobe): with it a caller can split bsdf_pdf into its two densities, the specular one being
// (bsdf_pdf - (1 - p) cos / pi) / p (src/rc/bsdf_projection.cpp samples the lobes apart).
INLINE float bsdf_specular_chance(Bsdf b, vec3 wo) {
  if (b.type == k_material_diffuse) return 0.0f;
  if (b.type == k_material_conductor) return 1.0f;
  if (b.type == k_material_phong) return phong_specular_chance(b);
  return plastic_specular_chance(b, wo);
}

INLINE vec3 phong_mirror(vec3 wo) { return vec3(-wo.x, -wo.y, wo.z); }

// f(wo, wi), 0 unless both lie above the shading surface. Lambert ignores wo.
INLINE vec3 bsdf_eval(Bsdf b, vec3 wo, vec3 wi) {
  if (wi.z <= 0.0f) return vec3(0.0f);
  if (b.type == k_material_diffuse) return b.albedo * k_inv_pi;
  if (wo.z <= 0.0f) return vec3(0.0f);
  if (b.type == k_material_phong) {
    float c = max(0.0f, dot(phong_mirror(wo), wi));
    return b.albedo * k_inv_pi + b.specular * ((b.alpha + 2.0f) * (0.5f * k_inv_pi) * pow(c, b.alpha));
  }
  vec3 h = normalize(wo + wi);
  float spec = ggx_specular(b.alpha, wo, wi, h);
  float vh = max(0.0f, dot(wo, h));
  if (b.type == k_material_conductor) return schlick_fresnel(b.specular, vh) * spec;
  vec3 fd = schlick_fresnel(b.specular, vh);
  float base = plastic_base_weight(b, wo.z) * plastic_base_weight(b, wi.z);
  vec3 dielectric = base * b.albedo * k_inv_pi + b.weight * fd * spec;
  vec3 metal = schlick_fresnel(b.albedo, vh) * spec;
  return (1.0f - b.metallic) * dielectric + b.metallic * metal;
}

// The density bsdf_sample draws wi with, per unit solid angle.
INLINE float bsdf_pdf(Bsdf b, vec3 wo, vec3 wi) {
  if (wi.z <= 0.0f) return 0.0f;
  float cosine = wi.z * k_inv_pi;
  if (b.type == k_material_diffuse) return cosine;
  if (wo.z <= 0.0f) return 0.0f;
  if (b.type == k_material_phong) {
    float p = phong_specular_chance(b);
    float c = max(0.0f, dot(phong_mirror(wo), wi));
    return (1.0f - p) * cosine + p * (b.alpha + 1.0f) * (0.5f * k_inv_pi) * pow(c, b.alpha);
  }
  vec3 h = normalize(wo + wi);
  float vndf = ggx_vndf_pdf(b.alpha, wo, h);
  if (b.type == k_material_conductor) return vndf;
  float p = plastic_specular_chance(b, wo);
  return (1.0f - p) * cosine + p * vndf;
}

INLINE BsdfSample no_bsdf_sample() {
  BsdfSample s;
  s.wi = vec3(0.0f, 0.0f, 1.0f);
  s.weight = vec3(0.0f);
  s.pdf = 0.0f;
  return s;
}

// Draws wi from u (u.x picks a lobe where there are two, u.y and u.z place the direction).
// Lambert is cosine sampling with weight = albedo exactly, as the diffuse-only renderer had it.
INLINE BsdfSample bsdf_sample(Bsdf b, vec3 wo, vec3 u) {
  BsdfSample s;
  if (b.type == k_material_diffuse) {
    s.wi = sample_cosine_hemisphere(vec2(u.y, u.z));
    s.weight = b.albedo;
    s.pdf = s.wi.z * k_inv_pi;
    if (!(s.wi.z > 0.0f)) return no_bsdf_sample();
    return s;
  }
  if (wo.z <= 0.0f) return no_bsdf_sample();
  if (b.type == k_material_phong) {
    if (u.x < phong_specular_chance(b)) {
      // cos(angle to r) = u^(1 / (n + 1)) around the mirror direction.
      float c = pow(max(u.y, 1e-30f), 1.0f / (b.alpha + 1.0f));
      float sn = sqrt(max(0.0f, 1.0f - c * c));
      vec2 cs = cos_sin_turns(u.z);
      vec3 r = phong_mirror(wo);
      vec3 t = abs(r.z) < 0.999f ? normalize(cross(vec3(0.0f, 0.0f, 1.0f), r)) : vec3(1.0f, 0.0f, 0.0f);
      vec3 bt = cross(r, t);
      s.wi = normalize(t * (sn * cs.x) + bt * (sn * cs.y) + r * c);
    } else {
      s.wi = sample_cosine_hemisphere(vec2(u.y, u.z));
    }
  } else {
    bool specular = b.type == k_material_conductor || u.x < plastic_specular_chance(b, wo);
    if (specular) {
      s.wi = reflect_about(wo, ggx_sample_vndf(b.alpha, wo, vec2(u.y, u.z)));
    } else {
      s.wi = sample_cosine_hemisphere(vec2(u.y, u.z));
    }
  }
  s.pdf = bsdf_pdf(b, wo, s.wi);
  if (!(s.wi.z > 0.0f) || !(s.pdf > 0.0f)) return no_bsdf_sample();
  s.weight = bsdf_eval(b, wo, s.wi) * (s.wi.z / s.pdf);
  return s;
}

// The Lambertian part k albedo of the BSDF at wo that the irradiance cache serves: the pixel's
// reflected indirect light is k albedo / pi E plus the rest of the BSDF, path-traced per pixel
// (path_tracer.h direct_sample). Any k is unbiased; this one leaves the rest small.
INLINE vec3 bsdf_lambert_part(Bsdf b, vec3 wo) {
  if (b.type == k_material_diffuse || b.type == k_material_phong) return b.albedo;
  if (b.type == k_material_conductor) return vec3(0.0f);
  return (1.0f - b.metallic) * plastic_base_weight(b, wo.z) * b.albedo;
}

ICVK_END
#endif
