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

// The same quantities in the form the derivatives use, computed without the recurrences'
// cancellation (docs/hessian.md). With e^ = e/|e|, h = |c|/|e| the distance from x to the edge's
// line, p^ = e^ x c^ the unit vector from x to the line's nearest point, s = r . e^ and s = h tan phi
// along the line, Q = h^2 sec^2 phi and
//   int s^m ds / Q^n = h^(m+1-2n) int sin^m(phi) cos^(2n-2-m)(phi) dphi
// over [phi_a, phi_b] (phi_b - phi_a = theta, the angle the edge subtends). The antiderivatives'
// differences are written so that no two terms cancel, whatever theta and wherever the edge lies on
// its line: with sigma = phi_a + phi_b, delta = pi - |sigma| (0 when the edge lies far out along
// its line, where cos phi is small all along it) and u = sin^2(delta/2),
//   int cos^2         = (theta - sin theta)/2 + u sin theta
//   int sin cos       = sgn(sigma) sin(delta) sin(theta) / 2
//   int cos^4         = g(theta) + 2 u sin(theta) sin^2(theta/2) + u^2 sin(theta) cos(theta),
//                       g(theta) = 3 theta/8 - sin(theta)/2 + sin(2 theta)/16
//   int sin cos^3     = sgn(sigma) sin(delta) sin(theta) (u + cos(delta) sin^2(theta/2)) / 2
//   int sin^2 cos^2   = (2 theta - sin 2 theta)/16 + u (1 - u) sin(theta) cos(theta)
// every term non-negative for theta <= pi/2 (the differences theta - sin theta and g by their
// series below 0.5 rad), so the float result keeps its relative precision where the recurrences
// lose ~1/theta^2 (I2) and ~1/theta^4 (I3). Then
//   q = int r / Q^2 dt = (h p^ A20 + e^ A21) / |e|
//   M = int r r^T / Q^3 dt = (h^2 A30 p^p^T + h A31 sym(p^, e^) + A32 e^e^T) / |e|
// (A_nm the integrals above), I1 = theta / |c| and I2 = A20 / |e|. c is computed as r x e from
// the nearer endpoint r (the same vector as r_a x r_b, without its cancellation for short edges).
struct IcEdgeMoments {
  vec3 c;  // r_a x r_b
  float i1;
  float i2;
  vec3 q;
  vec3 p_hat;  // M's parts: M = m_pp p^p^T + m_pe sym(p^, e^) + m_ee e^e^T
  vec3 e_hat;
  float m_pp;
  float m_pe;
  float m_ee;
};

// x - sin x, by its series below 0.5 (where the difference would cancel).
INLINE float ic_x_minus_sin(float x) {
  if (x >= 0.5f) return x - sin(x);
  float x2 = x * x;
  return x * x2 * (1.0f / 6.0f - x2 * (1.0f / 120.0f - x2 * (1.0f / 5040.0f - x2 * (1.0f / 362880.0f))));
}

// 3x/8 - sin(x)/2 + sin(2x)/16 = x^5/80 - x^7/672 + x^9/11520 - ... (below 0.5).
INLINE float ic_cos4_tail(float x) {
  if (x >= 0.5f) return 0.375f * x - 0.5f * sin(x) + 0.0625f * sin(2.0f * x);
  float x2 = x * x;
  float x5 = x2 * x2 * x;
  return x5 * (1.0f / 80.0f - x2 * (1.0f / 672.0f - x2 * (1.0f / 11520.0f - x2 * (127.5f / 39916800.0f))));
}

INLINE IcEdgeMoments ic_edge_moments(vec3 ra, vec3 rb) {
  IcEdgeMoments m;
  m.i1 = 0.0f;
  m.i2 = 0.0f;
  m.q = vec3(0.0f);
  m.p_hat = vec3(0.0f);
  m.e_hat = vec3(0.0f);
  m.m_pp = 0.0f;
  m.m_pe = 0.0f;
  m.m_ee = 0.0f;
  vec3 e = rb - ra;
  float ra2 = dot(ra, ra);
  float rb2 = dot(rb, rb);
  vec3 c = cross(ra2 <= rb2 ? ra : rb, e);
  m.c = c;
  float c2 = dot(c, c);
  float e2 = dot(e, e);
  // A line through x (or a zero-length edge): the terms vanish with n . c, except near it.
  if (!(e2 > 0.0f) || !(c2 > 1e-12f * min(ra2, rb2) * e2)) return m;
  float el = sqrt(e2);
  float cl = sqrt(c2);
  float h = cl / el;
  vec3 eh = e / el;
  vec3 ph = cross(eh, c / cl);
  float theta = atan(cl, dot(ra, rb));
  float phi_a = atan(dot(ra, eh), h);
  float sigma = 2.0f * phi_a + theta;  // phi_a + phi_b
  float delta = max(k_pi - abs(sigma), 0.0f);
  float sgn = sigma < 0.0f ? -1.0f : 1.0f;
  float st = sin(theta);
  float ct = cos(theta);
  float sh = sin(0.5f * theta);
  float sh2 = sh * sh;
  float sd = sin(delta);
  float cd = cos(delta);
  float sq = sin(0.5f * delta);
  float u = sq * sq;
  float c2i = 0.5f * ic_x_minus_sin(theta) + u * st;                       // int cos^2
  float sci = 0.5f * sgn * sd * st;                                         // int sin cos
  float c4i = ic_cos4_tail(theta) + 2.0f * u * st * sh2 + u * u * st * ct;  // int cos^4
  float sc3i = 0.5f * sgn * sd * st * (u + cd * sh2);                       // int sin cos^3
  float s2c2i = 0.0625f * ic_x_minus_sin(2.0f * theta) + u * (1.0f - u) * st * ct;  // int sin^2 cos^2
  float ih = 1.0f / h;
  float ih2 = ih * ih;
  float a20 = c2i * ih2 * ih;
  float a21 = sci * ih2;
  m.i1 = theta / cl;
  m.i2 = a20 / el;
  m.q = (h * a20 * ph + a21 * eh) / el;
  m.p_hat = ph;
  m.e_hat = eh;
  // h^2 A30 = C4 / h^3, h A31 = SC3 / h^3, A32 = S2C2 / h^3.
  float k = ih2 * ih / el;
  m.m_pp = c4i * k;
  m.m_pe = sc3i * k;
  m.m_ee = s2c2i * k;
  return m;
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
// (ic_edge_moments: hess f = 2 [sym(n x e, q) + (n . c)(4 M - I2 1)], the same as the integral form.)
INLINE void ic_hessian_add_edge(INOUT(IcHessianSums) s, vec3 ra, vec3 rb, vec3 n, float w) {
  IcEdgeMoments k = ic_edge_moments(ra, rb);
  vec3 e = rb - ra;
  float nc = dot(n, k.c);
  vec3 ne = cross(n, e);
  s.e += w * nc * k.i1;
  s.grad += w * (k.i1 * ne + (2.0f * nc) * k.q);
  mat3 mm = k.m_pp * outerProduct(k.p_hat, k.p_hat) + k.m_pe * ic_sym(k.p_hat, k.e_hat) +
            k.m_ee * outerProduct(k.e_hat, k.e_hat);
  mat3 m = ic_sym(ne, k.q) + nc * (4.0f * mm - k.i2 * mat3(1.0f));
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
