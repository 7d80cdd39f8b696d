// trig.h: cos and sin of an angle given in turns (fractions of 2π), by octant reduction and
// short Taylor polynomials on [0, π/4]. It exists so that sampling is bit-for-bit the same
// function on every device: GPU drivers' native sin/cos differ (NVIDIA's are approximate to
// about 2^-21, lavapipe has its own polynomials), while these use only +, * and floor, which
// round identically everywhere up to fused multiply-adds.
// Accuracy: within 2.4e-7 of the exact values (tests/core/trig_test.cpp).
#ifndef ICVK_SHARED_TRIG_H
#define ICVK_SHARED_TRIG_H
#include "prelude.h"

ICVK_BEGIN

// Returns (cos 2πt, sin 2πt) for any finite t (periodic with period 1).
// Reduces |t|, whose fraction |t| - floor(|t|) is exact in float (that of a negative t, t - floor(t),
// rounds and would cost up to 1.9e-7 more), and uses cos(-x) = cos x, sin(-x) = -sin x.
INLINE vec2 cos_sin_turns(float t) {
  float ta = abs(t);
  float x = (ta - floor(ta)) * 8.0f;  // position in octants, [0, 8)
  float o = floor(x);
  float f = x - o;  // exact
  uint oct = uint(o) & 7u;
  if ((oct & 1u) != 0u) f = 1.0f - f;  // odd octants measure from the next axis
  float a = f * 0.78539816339744830962f;  // [0, π/4]
  float a2 = a * a;
  float s = a * (1.0f + a2 * (-1.6666667e-1f + a2 * (8.3333333e-3f + a2 * (-1.9841270e-4f + a2 * 2.7557319e-6f))));
  float c = 1.0f + a2 * (-0.5f + a2 * (4.1666667e-2f + a2 * (-1.3888889e-3f + a2 * (2.4801587e-5f - a2 * 2.7557319e-7f))));
  // Octants 1, 2, 5, 6 swap the roles of cos and sin; cos < 0 in octants 2..5, sin < 0 in 4..7.
  bool swap_cs = ((oct + 1u) & 2u) != 0u;
  float cs = swap_cs ? s : c;
  float sn = swap_cs ? c : s;
  if (oct >= 2u && oct <= 5u) cs = -cs;
  if (oct >= 4u) sn = -sn;
  if (t < 0.0f) sn = -sn;
  return vec2(cs, sn);
}

ICVK_END
#endif
