// ic_hessian.h: the irradiance from a polygon of constant radiance, its translational gradient and
// its translational Hessian, summed edge by edge (groundwork for issue #6: Hessian-based error
// control, Jarosz et al. 2012, Schwarzhaupt et al. 2012; REFERENCE.md a.6). The same code is meant
// for the record kernel (cache_sample.comp) and the CPU; tests/core/ic_hessian_test.cpp checks it.
//
// Lambert's formula. A receiver x with unit normal n sees a polygon p_0 .. p_{k-1} of radiance L,
// entirely above its tangent plane, with the vertices counter-clockwise about n (right hand: then
// n . (r_a x r_b) >= 0 for the edges of a triangle above x). Per edge a -> b, with
//   r_a = p_a - x, r_b = p_b - x, e = p_b - p_a, c = r_a x r_b, theta = angle(r_a, r_b):
//   E = (L/2) sum_edges theta (n . c) / |c| = (L/2) sum_edges f,   f = (n . c) I1,
// and the form factor is F = E / (pi L) (REFERENCE.md a.6 item 4: I1 = theta / |c|).
//
// The edge integrals. With r(t) = r_a + t e, Q(t) = |r(t)|^2 = |r_a|^2 + 2 t (e . r_a) + t^2 |e|^2,
// and Q's discriminant |r_a|^2 |e|^2 - (e . r_a)^2 = |r_a x e|^2 = |c|^2:
//   I_n = int_0^1 dt / Q^n,   J_n = int_0^1 t dt / Q^n,   K_n = int_0^1 t^2 dt / Q^n.
// I1 = theta / |c| (the angle element is |c| dt / Q). From d/dt[(Q'/2) / Q^n] the recurrence
//   I_{n+1} = [ (e . r_b) / |r_b|^(2n) - (e . r_a) / |r_a|^(2n) + (2n - 1) |e|^2 I_n ] / (2 n |c|^2),
// from t = (Q'/2 - e . r_a) / |e|^2 and t^2 = (Q - 2 t (e . r_a) - |r_a|^2) / |e|^2
//   J_n = [ (1 / (2 (n-1))) (1/|r_a|^(2n-2) - 1/|r_b|^(2n-2)) - (e . r_a) I_n ] / |e|^2,
//   K_3 = [ I_2 - |r_a|^2 I_3 - 2 (e . r_a) J_3 ] / |e|^2.
// These are REFERENCE.md a.6 item 4's I2, J2, I3, J3, K3 exactly (checked: derived here, and
// against quadrature along the edge in the test).
//
// The derivatives (x moves, n and the polygon stay). dr/dx = -1, so
//   grad (n . c) = n x e             (dc = -dx x r_b - r_a x dx = e x dx),
//   grad (1/Q)   = 2 r / Q^2,   d/dx_j (r_i / Q^2) = -delta_ij / Q^2 + 4 r_i r_j / Q^3,
//   grad I1 = 2 int r / Q^2 = 2 q,   q = I2 r_a + J2 e,
//   hess I1 = 2 (-I2 1 + 4 int r r^T / Q^3),  int r r^T / Q^3 = I3 r_a r_a^T + J3 sym(r_a, e) + K3 e e^T,
// and with f = (n . c) I1 (n . c is linear in x):
//   grad f = I1 (n x e) + 2 (n . c) q                                            (REFERENCE g, times 2 pi)
//   hess f = 2 [ sym(n x e, q) + 2 (n . c) (I3 sym(r_a, r_a) + K3 sym(e, e) + 2 J3 sym(r_a, e))
//                - (n . c) I2 1 ],      sym(a, b) = a b^T + b a^T.
// So the form factor's Hessian term is +(1/pi)[...], with the same sign as its gradient term
// +(1/2pi)[...]. REFERENCE.md a.6 item 4 writes H_e = -(1/pi)[...]: that overall sign is WRONG for
// the g written beside it (the test's finite differences of Lambert's formula confirm the plus
// sign). Radiance only uses |lambda| of H, so its sign convention there never shows.
//
// Each edge term is antisymmetric: a -> b gives minus b -> a (c and e flip; I_n and int r / Q^n
// do not). An edge shared by triangles T (as a -> b) and T' (as b -> a) is therefore added once,
// with weight (L_T - L_T') / 2; the test checks that against the two triangles summed separately.
//
// Precision. The recurrences divide by |c|^2: edges subtending a small angle theta from x lose
// about 1/theta^2 (I2) and 1/theta^4 (I3) of float precision to cancellation. An edge on a line
// through x (|c|^2 <= 1e-12 |r_a|^2 |e|^2) or of zero length is skipped: its E term is 0, but
// its gradient and Hessian terms are lost there.
#ifndef ICVK_SHARED_IC_HESSIAN_H
#define ICVK_SHARED_IC_HESSIAN_H
#include "prelude.h"

ICVK_BEGIN

// The integrals of one edge seen from x (r_a, r_b relative to x), all zero for a degenerate edge.
struct IcEdgeIntegrals {
  float i1;
  float i2;
  float j2;
  float i3;
  float j3;
  float k3;
};

INLINE IcEdgeIntegrals ic_edge_integrals(vec3 ra, vec3 rb) {
  IcEdgeIntegrals k;
  k.i1 = 0.0f;
  k.i2 = 0.0f;
  k.j2 = 0.0f;
  k.i3 = 0.0f;
  k.j3 = 0.0f;
  k.k3 = 0.0f;
  vec3 e = rb - ra;
  vec3 c = cross(ra, rb);
  float c2 = dot(c, c);
  float e2 = dot(e, e);
  float ra2 = dot(ra, ra);
  float rb2 = dot(rb, rb);
  if (!(e2 > 0.0f) || !(c2 > 1e-12f * ra2 * e2)) return k;
  float era = dot(e, ra);
  float erb = dot(e, rb);
  float cl = sqrt(c2);
  float inv_ra2 = 1.0f / ra2;
  float inv_rb2 = 1.0f / rb2;
  k.i1 = atan(cl, dot(ra, rb)) / cl;
  k.i2 = (erb * inv_rb2 - era * inv_ra2 + e2 * k.i1) / (2.0f * c2);
  k.j2 = (0.5f * (inv_ra2 - inv_rb2) - era * k.i2) / e2;
  k.i3 = (erb * inv_rb2 * inv_rb2 - era * inv_ra2 * inv_ra2 + 3.0f * e2 * k.i2) / (4.0f * c2);
  k.j3 = (0.25f * (inv_ra2 * inv_ra2 - inv_rb2 * inv_rb2) - era * k.i3) / e2;
  k.k3 = (k.i2 - ra2 * k.i3 - 2.0f * era * k.j3) / e2;
  return k;
}

// a b^T + b a^T
INLINE mat3 ic_sym(vec3 a, vec3 b) { return outerProduct(a, b) + outerProduct(b, a); }

// Running sums: E, its gradient and its Hessian (symmetric) with respect to x, in the frame the
// edge vectors and n are given in.
struct IcHessianSums {
  float e;
  vec3 grad;
  mat3 hess;
};

INLINE IcHessianSums ic_hessian_empty() {
  IcHessianSums s;
  s.e = 0.0f;
  s.grad = vec3(0.0f);
  s.hess = mat3(0.0f);
  return s;
}

// Adds w times edge a -> b's terms f, grad f, hess f (header comment): w = L/2 gives irradiance,
// w = 1/(2 pi) the form factor, w = (L_T - L_T')/2 a shared edge (a -> b in T).
INLINE void ic_hessian_add_edge(INOUT(IcHessianSums) s, vec3 ra, vec3 rb, vec3 n, float w) {
  IcEdgeIntegrals k = ic_edge_integrals(ra, rb);
  vec3 e = rb - ra;
  float nc = dot(n, cross(ra, rb));
  vec3 ne = cross(n, e);
  vec3 q = k.i2 * ra + k.j2 * e;
  s.e += w * nc * k.i1;
  s.grad += w * (k.i1 * ne + (2.0f * nc) * q);
  mat3 m = ic_sym(ne, q) +
           (2.0f * nc) * (k.i3 * ic_sym(ra, ra) + k.k3 * ic_sym(e, e) + (2.0f * k.j3) * ic_sym(ra, e)) -
           (nc * k.i2) * mat3(1.0f);
  s.hess += (2.0f * w) * m;
}

// A triangle p0 p1 p2 (counter-clockwise about n, entirely above x's tangent plane) of radiance l.
INLINE IcHessianSums ic_hessian_triangle(vec3 x, vec3 n, vec3 p0, vec3 p1, vec3 p2, float l) {
  IcHessianSums s = ic_hessian_empty();
  vec3 r0 = p0 - x;
  vec3 r1 = p1 - x;
  vec3 r2 = p2 - x;
  float w = 0.5f * l;
  ic_hessian_add_edge(s, r0, r1, n, w);
  ic_hessian_add_edge(s, r1, r2, n, w);
  ic_hessian_add_edge(s, r2, r0, n, w);
  return s;
}

// The tangent-plane block of H in the orthonormal tangents t, b: (H_tt, H_tb, H_bb).
INLINE vec3 ic_hessian_tangent(mat3 h, vec3 t, vec3 b) {
  return vec3(dot(t, h * t), dot(t, h * b), dot(b, h * b));
}

// The eigen-decomposition of the symmetric [[m.x, m.y], [m.y, m.z]]: values ordered by magnitude,
// |values.x| >= |values.y|, axis0 the unit eigenvector of values.x, (-axis0.y, axis0.x) that of
// values.y. With mean = (a + d)/2, h = (a - d)/2, r = |(h, b)|: lambda = mean +- r, and the
// eigenvector of mean + r is (r + h, b) for h >= 0, (b, r - h) otherwise (neither component pair
// cancels). h and b are scaled by max(|h|, |b|) first, so huge entries do not overflow and nearly
// isotropic ones keep their direction; exactly isotropic (or NaN) input returns the x axis.
struct IcEigen2 {
  vec2 values;
  vec2 axis0;
};

INLINE IcEigen2 ic_eigen_sym2(vec3 m) {
  IcEigen2 r;
  float mean = 0.5f * m.x + 0.5f * m.z;
  float h = 0.5f * m.x - 0.5f * m.z;
  float s = max(abs(h), abs(m.y));
  r.values = vec2(mean);
  r.axis0 = vec2(1.0f, 0.0f);
  if (!(s > 0.0f)) return r;
  float hs = h / s;
  float bs = m.y / s;
  float rad = sqrt(hs * hs + bs * bs);  // in [1, sqrt 2]
  vec2 v = normalize(hs >= 0.0f ? vec2(rad + hs, bs) : vec2(bs, rad - hs));
  float hi = mean + s * rad;
  float lo = mean - s * rad;
  if (abs(lo) > abs(hi)) {
    r.values = vec2(lo, hi);
    r.axis0 = vec2(-v.y, v.x);
  } else {
    r.values = vec2(hi, lo);
    r.axis0 = v;
  }
  return r;
}

// R = (eps / |lambda|)^(1/4), at most max_radius; lambda = 0 (or NaN) gives max_radius, a huge
// lambda a small positive radius (0 only for lambda = inf). eps > 0 carries the constant of the
// error model: over a disk of radius R, (1/2) int |lambda| x^2 = (pi/8) |lambda| R^4, so a
// per-axis budget eps_t gives eps = 8 eps_t / pi (half the budget per axis: REFERENCE.md a.6's
// 4 eps/(pi |lambda|)), and Radiance's (4 / |lambda|)^(1/4) after its radiance normalisation: the constant is the
// caller's ([R] there, not settled here).
INLINE float ic_hessian_radius(float lambda, float eps, float max_radius) {
  float q = sqrt(sqrt(abs(lambda)));
  float num = sqrt(sqrt(eps));
  return q * max_radius > num ? num / q : max_radius;
}

// The record's principal axes and radii from H: u (largest |lambda|, smallest radius) and v in
// the tangent plane (t, b), the eigenvalues, and the radii (radii.x <= radii.y).
struct IcHessianAxes {
  vec3 u;
  vec3 v;
  vec2 values;
  vec2 radii;
};

INLINE IcHessianAxes ic_hessian_axes(mat3 h, vec3 t, vec3 b, float eps, float max_radius) {
  IcEigen2 g = ic_eigen_sym2(ic_hessian_tangent(h, t, b));
  IcHessianAxes a;
  a.u = g.axis0.x * t + g.axis0.y * b;
  a.v = g.axis0.x * b - g.axis0.y * t;
  a.values = g.values;
  a.radii = vec2(ic_hessian_radius(g.values.x, eps, max_radius), ic_hessian_radius(g.values.y, eps, max_radius));
  return a;
}

ICVK_END

#endif
