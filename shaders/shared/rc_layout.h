// rc_layout.h: where a glossy material's BSDF table and the tilt matrices lie in their buffers
// (rc_bsdf.h and rc_rotate.h read them, src/rc/ writes them), apart from the reading code so the host can include it
// without defining the texel accessor.
#ifndef ICVK_SHARED_RC_LAYOUT_H
#define ICVK_SHARED_RC_LAYOUT_H
#include "prelude.h"

ICVK_BEGIN

// A material's table (rc_bsdf.h). parts 1: each entry is the material's own f_l^m; parts 4 (a
// textured lobe whose albedo or metallic vary over the surface): each entry is four, the
// projections of the lobe at the corners albedo 0 or 1 by metallic 0 or 1, which the pixel's
// albedo and metallic combine bilinearly (the BSDF is bilinear in them, per channel). A pixel whose
// (textured) roughness is below min_roughness is not served: its lobe is too glossy for the order.
struct RcBsdfTable {
  uint base;
  uint order;
  uint cos_samples;
  uint slices;
  float roughness_lo;
  float roughness_hi;
  uint parts;
  float min_roughness;
};
const uint k_rc_parts_plain = 1u;
const uint k_rc_parts_corners = 4u;

// The lobe at a pixel as its table reads it: the roughness, and for a table of corners its
// albedo and metallic. `corners` false reads part 0 alone: a kernel without textures passes
// false, so that the corner reads fold away.
struct RcLobe {
  float roughness;
  vec3 albedo;
  float metallic;
  bool corners;
};
INLINE RcLobe rc_plain_lobe(float roughness) {
  RcLobe l;
  l.roughness = roughness;
  l.albedo = vec3(0.0f);
  l.metallic = 0.0f;
  l.corners = false;
  return l;
}
INLINE RcLobe rc_pixel_lobe(RcBsdfTable t, float roughness, vec3 albedo, float metallic, bool textured) {
  RcLobe l = rc_plain_lobe(roughness);
  l.albedo = albedo;
  l.metallic = metallic;
  l.corners = textured && t.parts == k_rc_parts_corners;
  return l;
}

// Whether the records serve a pixel of this lobe: not where its textured roughness is glossier
// than the order reaches (the direct pass path-traces its rest there).
INLINE bool rc_serves_lobe(RcBsdfTable t, float roughness) { return roughness >= t.min_roughness; }

// A table of tilt matrices (rc_rotate.h): `samples` tilts evenly spaced over [0, max_tilt].
struct RcTiltTable {
  uint base;
  uint order;
  uint samples;
  float max_tilt;
};

// Coefficients with m >= 0 of order n: n (n + 1) / 2, index l (l + 1) / 2 + m; those with m < 0:
// n (n - 1) / 2, index l (l - 1) / 2 + |m| - 1.
INLINE uint rc_even_count(uint order) { return order * (order + 1u) / 2u; }
INLINE uint rc_even_index(int l, int m) { return uint(l * (l + 1) / 2 + m); }
INLINE uint rc_odd_count(uint order) { return order * (order - 1u) / 2u; }
INLINE uint rc_odd_index(int l, int m) { return uint(l * (l - 1) / 2 - m - 1); }

// Floats per tilt in a tilt table: the even block then the odd block.
INLINE uint rc_tilt_slice_size(uint order) {
  uint e = rc_even_count(order), o = rc_odd_count(order);
  return e * e + o * o;
}

// One coefficient of a radiance record, per colour channel (rc_record.h): mu, its translational
// gradients along the record's tangent and bitangent, its rotational gradients.
struct RcCoefficient {
  vec3 mu;
  vec3 trans_x;
  vec3 trans_y;
  vec3 rot_x;
  vec3 rot_y;
};
// In the records' coefficient buffer, a coefficient is these 15 floats in this order, packed (60
// bytes; record r's coefficient c at (r order^2 + c) k_rc_coefficient_floats).
const uint k_rc_coefficient_floats = 15u;

// The radiance splat's result per pixel (rc_splat.comp writes it, rc_resolve.comp and the host's
// stats read it): xyz the reflected light, w the weight sum of the records it came from (0: the
// nearest record's, none had weight), -2 - the weight sum when lavapipe's loop budget left some
// records out, k_rc_grazing where the view is too grazing for them (rc_serves_view), and
// k_rc_not_served where the records do not serve the pixel.
const float k_rc_not_served = -1.0f;
// A pixel seen at a grazing angle (cos theta_o in its shading frame below --rc-min-view-cos) is
// not served either: its mirror direction lies near the records' horizon, where the records are
// least accurate, and the direct pass path-traces its glossy rest instead (docs/radiance-cache.md,
// "Grazing views").
const float k_rc_grazing = -1.5f;
INLINE bool rc_serves_view(float cos_o, float min_cos) { return cos_o >= min_cos; }
INLINE float rc_cut_weight(float weights) { return -2.0f - weights; }
INLINE bool rc_result_cut(float w) { return w <= -2.0f; }
INLINE bool rc_result_served(float w) { return w >= 0.0f || rc_result_cut(w); }

ICVK_END
#endif
