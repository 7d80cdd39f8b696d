// hsh.h: hemispherical harmonics (Gautron, Křivánek, Pattanaik, Bouatouch, EGSR 2004), the basis
// radiance records store incident radiance in (docs/radiance-cache.md). Shared by the kernels and
// the CPU code (BSDF projection tables, tests).
//
// On the upper hemisphere of a frame (z up; theta from z, phi from x towards y), with x = 2 cos
// theta - 1 mapping [0, pi/2] onto [-1, 1]:
//   H_l^m  = sqrt(2) K_l^m  cos(m phi)   P_l^m(x)    m > 0
//   H_l^0  =         K_l^0               P_l^0(x)
//   H_l^m  = sqrt(2) K_l^|m| sin(|m| phi) P_l^|m|(x)  m < 0
//   K_l^m  = sqrt((2l + 1) (l - |m|)! / (2 pi (l + |m|)!))
// P_l^m the associated Legendre functions (with the Condon-Shortley phase: only the sign of odd-m
// functions depends on it). They are orthonormal over the hemisphere (tests/core/hsh_test.cpp).
// Order n holds bands l = 0 .. n - 1: n^2 coefficients, index l (l + 1) + m.
#ifndef ICVK_SHARED_HSH_H
#define ICVK_SHARED_HSH_H
#include "prelude.h"

ICVK_BEGIN

// Order 10 (100 coefficients per channel) is the highest the radiance-caching papers use.
const uint k_hsh_max_order = 10u;
const uint k_hsh_max_count = 100u;
const float k_sqrt2 = 1.41421356237309504880f;

INLINE uint hsh_count(uint order) { return order * order; }
INLINE uint hsh_index(int l, int m) { return uint(l * (l + 1) + m); }
INLINE int hsh_band(uint index) { return int(floor(sqrt(float(index) + 0.5f))); }

// K_l^m.
INLINE float hsh_normalization(int l, int m) {
  int am = abs(m);
  float ratio = 1.0f;  // (l - |m|)! / (l + |m|)!, as a product so it never overflows
  // A fixed trip count here and in hsh_legendre (lavapipe's loop cap: see hsh_multiple_angle).
  for (int i = 0; i < 2 * int(k_hsh_max_order); ++i) {
    int k = l - am + 1 + i;
    if (k <= l + am) ratio /= float(k);
  }
  return sqrt(float(2 * l + 1) * ratio / k_two_pi);
}

// P_l^m(x) for 0 <= m <= l, by the usual upward recurrence in l from P_m^m (P_{m-1}^m = 0).
INLINE float hsh_legendre(int l, int m, float x) {
  float pmm = 1.0f;
  float s = sqrt(max(0.0f, (1.0f - x) * (1.0f + x)));
  float odd = 1.0f;
  for (int i = 1; i < int(k_hsh_max_order); ++i) {
    if (i <= m) {
      pmm *= -odd * s;
      odd += 2.0f;
    }
  }
  float p_prev = 0.0f;
  float p = pmm;
  for (int k = 1; k < int(k_hsh_max_order); ++k) {
    if (k > m && k <= l) {
      float next = (x * float(2 * k - 1) * p - float(k + m - 1) * p_prev) / float(k - m);
      p_prev = p;
      p = next;
    }
  }
  return p;
}

// The angle a + b from (cos a, sin a) and (cos b, sin b): the azimuthal factors cos(m phi),
// sin(m phi) are built by repeated turns.
INLINE vec2 hsh_turn(vec2 a, vec2 b) { return vec2(a.x * b.x - a.y * b.y, a.y * b.x + a.x * b.y); }

// (cos m a, sin m a) from (cos a, sin a), 0 <= m < k_hsh_max_order.
// Every loop of this file has a fixed trip count, its steps switched by a condition, so that the
// driver unrolls it. lavapipe ends every loop of an invocation once its loops have run 65535
// iterations in total, silently (docs/architecture.md), and counts each loop's iterations for the
// whole SIMD batch: with data-dependent bounds, the record kernel (a lane per coefficient, each
// summing 1026 strata with three basis functions each) ran past the cap from coefficient (4, 4)
// on, and its coefficients and then its sums came out wrong while the probes' few evaluations
// were right (tests/gpu/rc_cache_test.cpp).
INLINE vec2 hsh_multiple_angle(vec2 cs, int m) {
  vec2 r = vec2(1.0f, 0.0f);
  for (int i = 0; i < int(k_hsh_max_order) - 1; ++i) {
    if (i < m) r = hsh_turn(r, cs);
  }
  return r;
}

// (cos phi, sin phi) of a direction; (1, 0) on the pole, where every m != 0 function is 0.
INLINE vec2 hsh_azimuth(vec3 w) {
  float rho = sqrt(w.x * w.x + w.y * w.y);
  return rho > 1e-12f ? vec2(w.x, w.y) / rho : vec2(1.0f, 0.0f);
}

// H_l^m(w) for a unit w with w.z >= 0 (below the horizon, the value at the horizon).
INLINE float hsh_basis(int l, int m, vec3 w) {
  float x = 2.0f * clamp(w.z, 0.0f, 1.0f) - 1.0f;
  int am = abs(m);
  float v = hsh_normalization(l, m) * hsh_legendre(l, am, x);
  if (m == 0) return v;
  vec2 em = hsh_multiple_angle(hsh_azimuth(w), am);  // (cos m phi, sin m phi)
  return k_sqrt2 * v * (m > 0 ? em.x : em.y);
}

// Every H_l^m(w) of order `order` into h[0 .. order^2): the recurrences run once per m instead of
// once per function. Entries past order^2 are not written (in GLSL, an out array's unwritten
// entries are undefined after the call).
INLINE void hsh_eval(uint order, vec3 w, OUT_ARRAY(float, h, k_hsh_max_count)) {
  int n = int(order);
  float x = 2.0f * clamp(w.z, 0.0f, 1.0f) - 1.0f;
  float s = sqrt(max(0.0f, (1.0f - x) * (1.0f + x)));
  vec2 e = hsh_azimuth(w);
  vec2 em = vec2(1.0f, 0.0f);
  float pmm = 1.0f;  // P_m^m(x)
  for (int m = 0; m < n; ++m) {
    if (m > 0) {
      pmm *= -float(2 * m - 1) * s;
      em = hsh_turn(em, e);
    }
    float p_prev = 0.0f;  // P_{l-1}^m (0 at l = m, which the recurrence's first step needs)
    float p = pmm;        // P_l^m
    for (int l = m; l < n; ++l) {
      if (l > m) {
        float next = (x * float(2 * l - 1) * p - float(l + m - 1) * p_prev) / float(l - m);
        p_prev = p;
        p = next;
      }
      float v = hsh_normalization(l, m) * p;
      if (m == 0) {
        h[hsh_index(l, 0)] = v;
      } else {
        h[hsh_index(l, m)] = k_sqrt2 * v * em.x;
        h[hsh_index(l, -m)] = k_sqrt2 * v * em.y;
      }
    }
  }
}

// The coefficients of f(R_z(-a) w), f rotated by angle a about z, from those of f, given
// (cos a, sin a): each (m, -m) pair turns by m a. Exact (the azimuthal factors are a Fourier
// series); an isotropic BSDF's projection at azimuth phi_o is its table's at 0 turned by phi_o.
INLINE void hsh_rotate_z(uint order, vec2 cs, INOUT_ARRAY(float, c, k_hsh_max_count)) {
  int n = int(order);
  vec2 em = vec2(1.0f, 0.0f);
  for (int m = 1; m < n; ++m) {
    em = hsh_turn(em, cs);
    for (int l = m; l < n; ++l) {
      uint ip = hsh_index(l, m);
      uint ineg = hsh_index(l, -m);
      float a = c[ip];
      float b = c[ineg];
      c[ip] = a * em.x - b * em.y;
      c[ineg] = a * em.y + b * em.x;
    }
  }
}

// Radiance records hold the cosine-weighted incident radiance, mu_l^m = integral of L cos theta
// H_l^m (docs/radiance-cache.md says why not L itself): its first coefficient is the irradiance
// over sqrt(2 pi), since H_0^0 = 1 / sqrt(2 pi).
INLINE float hsh_irradiance(float mu00) { return sqrt(k_two_pi) * mu00; }

ICVK_END
#endif
