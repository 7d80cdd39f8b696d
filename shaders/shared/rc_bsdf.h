// rc_bsdf.h: a glossy material's BSDF projected onto hemispherical harmonics (hsh.h), read from its
// table, and the light a radiance record's coefficients reflect through it (docs/radiance-cache.md).
// The same code on the GPU and the CPU (src/rc/bsdf_projection.cpp builds the tables).
//
// A record holds the cosine-weighted incident radiance mu_l^m = integral of L cos theta H_l^m over
// its hemisphere; a table holds the BSDF's projection without the cosine, so for an outgoing
// direction wo = (sin theta_o cos phi_o, sin theta_o sin phi_o, cos theta_o)
//   f_l^m(wo) = integral over the hemisphere of f(wo, w) H_l^m(w) dw,
//   L_o(wo)   = integral of L f cos = sum over l, m of mu_l^m f_l^m(wo).
// An isotropic lobe at phi_o is the lobe at phi_o = 0 turned by phi_o about the normal, and at
// phi_o = 0 it is even in phi, so its m < 0 coefficients vanish. A table therefore holds only
// m >= 0, at phi_o = 0, for cos theta_o at cos_samples points (i + 0.5) / cos_samples and for
// `slices` roughness values evenly spaced over [roughness_lo, roughness_hi] (textured roughness
// interpolates between slices); turning by phi_o gives f_l^m(wo) = t_l^|m| cos(m phi_o) for m > 0
// and t_l^|m| sin(|m| phi_o) for m < 0, which rc_reflected folds into its sum.
//
// A textured lobe's albedo and metallic vary over the surface too. f is bilinear in them, per
// channel (the Lambert base and Schlick's Fresnel of the metal are linear in the albedo, the two
// layers mix by metallic), so such a table (parts 4) holds each entry at the four corners
// albedo 0 / 1 by metallic 0 / 1, and a pixel combines them with its own albedo and metallic.
//
// The includer defines vec4 rc_bsdf_texel(uint index): part p of entry (slice s, cos sample i,
// even index e) of a table at `base` is texel base + ((s cos_samples + i) rc_even_count(order) + e)
// parts + p, rgb in xyz;
// and vec3 rc_record_mu(uint record, uint index), coefficient `index` of a record's mu (read
// from where the records lie: an array parameter instead made lavapipe's compile of a probe
// kernel 6x slower, 5.9 s against 0.97 s).
#ifndef ICVK_SHARED_RC_BSDF_H
#define ICVK_SHARED_RC_BSDF_H
#include "prelude.h"
#include "hsh.h"
#include "rc_layout.h"

ICVK_BEGIN

// Where x falls among `count` samples: (first, second, weight of the second), clamped to the ends.
INLINE vec3 rc_lerp_position(float x, uint count) {
  float p = clamp(x, 0.0f, float(count - 1u));
  float i0 = min(floor(p), float(count - 1u));
  float i1 = min(i0 + 1.0f, float(count - 1u));
  return vec3(i0, i1, p - i0);
}

INLINE vec3 rc_bsdf_entry(RcBsdfTable t, uint slice, uint cos_index, uint e, uint part) {
  return vec3(rc_bsdf_texel(t.base + ((slice * t.cos_samples + cos_index) * rc_even_count(t.order) + e) * t.parts + part));
}

// One part of t_l^|m| at (roughness, cos theta_o), bilinear in the slice and the cosine.
INLINE vec3 rc_bsdf_part(RcBsdfTable t, vec3 slice_pos, vec3 cos_pos, uint e, uint part) {
  uint s0 = uint(slice_pos.x), s1 = uint(slice_pos.y), c0 = uint(cos_pos.x), c1 = uint(cos_pos.y);
  vec3 a = mix(rc_bsdf_entry(t, s0, c0, e, part), rc_bsdf_entry(t, s0, c1, e, part), cos_pos.z);
  vec3 b = mix(rc_bsdf_entry(t, s1, c0, e, part), rc_bsdf_entry(t, s1, c1, e, part), cos_pos.z);
  return mix(a, b, slice_pos.z);
}

// t_l^|m| of the pixel's lobe: part 0, or the corners combined by its albedo and metallic.
INLINE vec3 rc_bsdf_coefficient(RcBsdfTable t, vec3 slice_pos, vec3 cos_pos, uint e, RcLobe lobe) {
  vec3 f00 = rc_bsdf_part(t, slice_pos, cos_pos, e, 0u);
  if (!lobe.corners) return f00;
  vec3 dielectric = mix(f00, rc_bsdf_part(t, slice_pos, cos_pos, e, 1u), lobe.albedo);
  vec3 metal = mix(rc_bsdf_part(t, slice_pos, cos_pos, e, 2u), rc_bsdf_part(t, slice_pos, cos_pos, e, 3u), lobe.albedo);
  return mix(dielectric, metal, lobe.metallic);
}

// Positions of a roughness and of cos theta_o among the table's samples.
INLINE vec3 rc_slice_position(RcBsdfTable t, float roughness) {
  float span = t.roughness_hi - t.roughness_lo;
  float x = t.slices > 1u && span > 0.0f ? (roughness - t.roughness_lo) / span * float(t.slices - 1u) : 0.0f;
  return rc_lerp_position(x, t.slices);
}
INLINE vec3 rc_cos_position(RcBsdfTable t, float cos_o) {
  return rc_lerp_position(cos_o * float(t.cos_samples) - 0.5f, t.cos_samples);
}

// L_o(wo) from a record's coefficients mu (order t.order, in the frame wo is given in).
INLINE vec3 rc_reflected(RcBsdfTable t, RcLobe lobe, vec3 wo, uint record) {
  if (wo.z <= 0.0f) return vec3(0.0f);
  vec3 sp = rc_slice_position(t, lobe.roughness);
  vec3 cp = rc_cos_position(t, wo.z);
  vec2 e = hsh_azimuth(wo);
  int n = int(t.order);
  vec3 sum = vec3(0.0f);
  vec2 em = vec2(1.0f, 0.0f);  // (cos m phi_o, sin m phi_o)
  for (int m = 0; m < n; ++m) {
    if (m > 0) em = hsh_turn(em, e);
    for (int l = m; l < n; ++l) {
      vec3 f = rc_bsdf_coefficient(t, sp, cp, rc_even_index(l, m), lobe);
      vec3 turned = m == 0 ? rc_record_mu(record, hsh_index(l, 0))
                           : rc_record_mu(record, hsh_index(l, m)) * em.x + rc_record_mu(record, hsh_index(l, -m)) * em.y;
      sum += f * turned;
    }
  }
  return sum;
}

ICVK_END
#endif
