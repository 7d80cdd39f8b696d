// rc_layout.h: where a glossy material's BSDF table lies in its buffer (rc_bsdf.h reads it,
// src/rc/bsdf_projection.cpp writes it), apart from the reading code so the host can include it
// without defining the texel accessor.
#ifndef ICVK_SHARED_RC_LAYOUT_H
#define ICVK_SHARED_RC_LAYOUT_H
#include "prelude.h"

ICVK_BEGIN

struct RcBsdfTable {
  uint base;
  uint order;
  uint cos_samples;
  uint slices;
  float roughness_lo;
  float roughness_hi;
};

// Coefficients with m >= 0 of order n: n (n + 1) / 2, index l (l + 1) / 2 + m.
INLINE uint rc_even_count(uint order) { return order * (order + 1u) / 2u; }
INLINE uint rc_even_index(int l, int m) { return uint(l * (l + 1) / 2 + m); }

ICVK_END
#endif
