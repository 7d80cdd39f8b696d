// ic_hessian_mesh.h: a record's irradiance Hessian (and a second translational gradient) from its
// hemisphere of hit points, the same code in the record kernel (cache_sample.comp) and on the CPU
// (src/ic/cpu_cache.cpp). The per-edge form-factor math is ic_hessian.h; docs/hessian.md derives
// what is used here.
//
// Vertices. Stratum (j, k) of the M x N hemisphere (ring j from the pole, sector k) gives the hit
// point p_jk = d_jk w_jk in the record's local frame (z the normal, the record at the origin), with
// w_jk its jittered sample direction, d_jk its hit distance (escaped rays: far_distance, the scene's
// "infinity") and L_jk its radiance. Two more kinds of vertex close the mesh over the whole
// hemisphere: a horizon ring j = M (the direction of (M-1, k) laid onto the tangent plane, with
// that stratum's distance and radiance) and a pole vertex (the data of ring 0's stratum nearest
// the normal, at the normal's direction). Radiance's ambcomp.c leaves the mesh open at its outer
// sample ring; closed, a constant-radiance hemisphere has exactly zero gradient and Hessian (its
// interior edges cancel and its rim lies in the tangent plane), where an open rim reports the
// rim's own form-factor derivatives.
//
// Occlusion Hessian (Schwarzhaupt et al. 2012, as Radiance implements it): quad (j, k), between
// rings j and j + 1 and sectors k and k + 1, is split into T1 = (A, C, D) and T2 = (A, D, B) with
// A = (j, k), B = (j, k+1), C = (j+1, k), D = (j+1, k+1), both counter-clockwise about z; fan
// triangle k = (P, (0, k), (0, k+1)) covers the cap. Each triangle carries the radiance of its
// farthest vertex (the surface behind an occluding edge is the one light comes from), and
//   E = sum_T L_T F_T,  grad E = sum_T L_T grad F_T,  H = sum_T L_T hess F_T
// with F_T in irradiance units (ic_hessian.h with w = L/2). An edge is shared by two triangles
// that run it in opposite directions, so it is evaluated once, from quad (j, k), with weight
// (L_T - L_T') / 2:
//   radial A -> C:     T1(j, k) and T2(j, k-1)
//   diagonal A -> D:   T2(j, k) and T1(j, k)
//   ring A -> B:       T1(j-1, k) (or fan k for j = 0) and T2(j, k)
//   horizon C -> D:    T1(M-1, k) alone (j = M - 1)
//   pole P -> (0, k):  fan k and fan k-1 (j = 0)
// A stratum without a sample (below the geometric surface) removes the triangles it is a corner
// of; their edges then weigh only what the other side brings.
//
// Radiometric (occlusion-unaware, Jarosz et al. 2012) and geometric Hessians: every stratum is a
// patch of its own, the spherical quad of its cell bounds (sin^2 theta = j/M .. (j+1)/M,
// phi = 2 pi k/N .. 2 pi (k+1)/N) at its hit distance, with its radiance (radiometric) or unit
// radiance (geometric). Neighbours at different depths leave their side edges uncancelled, and
// nothing hides one patch behind another.
//
// Every variant also sums the same edges at unit radiance (the "unit" channel) for the relative
// form: with luminance values normalised as v' = 0.99 v / mean(v) + 0.01 (Radiance ambcomp.c,
// Schwarzhaupt's relative error robust to black occluders), H' = (0.99 H_Y / mean(Y) + 0.01 H_1) / pi
// is the Hessian of E / E_mean in 1/length^2, which sizes the records (ic_hessian_record.h).
//
// The includer defines vec4 ic_stratum(uint j, uint k) (radiance, hit distance) and
// vec3 ic_stratum_dir(uint j, uint k) (the local sample direction).
#ifndef ICVK_SHARED_IC_HESSIAN_MESH_H
#define ICVK_SHARED_IC_HESSIAN_MESH_H
#include "prelude.h"
#include "ic_common.h"
#include "ic_hessian.h"
#include "ray.h"
#include "trig.h"

ICVK_BEGIN

// Sums in the local frame: E, its gradient (3D) and the tangent-plane Hessian (xx, xy, yy), per
// colour channel and for the unit-radiance channel.
struct IcMeshSums {
  vec4 e;  // rgb, unit
  vec3 grad_r;
  vec3 grad_g;
  vec3 grad_b;
  vec3 grad_unit;
  vec3 hess_r;
  vec3 hess_g;
  vec3 hess_b;
  vec3 hess_unit;
};

INLINE IcMeshSums ic_mesh_empty() {
  IcMeshSums s;
  s.e = vec4(0.0f);
  s.grad_r = vec3(0.0f);
  s.grad_g = vec3(0.0f);
  s.grad_b = vec3(0.0f);
  s.grad_unit = vec3(0.0f);
  s.hess_r = vec3(0.0f);
  s.hess_g = vec3(0.0f);
  s.hess_b = vec3(0.0f);
  s.hess_unit = vec3(0.0f);
  return s;
}

INLINE void ic_mesh_merge(INOUT(IcMeshSums) a, IcMeshSums b) {
  a.e += b.e;
  a.grad_r += b.grad_r;
  a.grad_g += b.grad_g;
  a.grad_b += b.grad_b;
  a.grad_unit += b.grad_unit;
  a.hess_r += b.hess_r;
  a.hess_g += b.hess_g;
  a.hess_b += b.hess_b;
  a.hess_unit += b.hess_unit;
}

// Edge a -> b's f, grad f and the tangent block (xx, xy, yy) of hess f for n = z (ic_hessian.h's
// ic_hessian_add_edge with n = (0, 0, 1), only the entries the records use).
struct IcEdgeTerms {
  float f;
  vec3 grad;
  vec3 hess;
};

INLINE IcEdgeTerms ic_edge_terms_local(vec3 ra, vec3 rb) {
  IcEdgeMoments k = ic_edge_moments(ra, rb);
  vec3 e = rb - ra;
  float nc = k.c.z;
  vec3 ne = vec3(-e.y, e.x, 0.0f);
  IcEdgeTerms t;
  t.f = nc * k.i1;
  t.grad = k.i1 * ne + (2.0f * nc) * k.q;
  // 2 [sym(ne, q) + nc (4 M - I2 1)], entries xx, xy, yy.
  vec3 p = k.p_hat;
  vec3 u = k.e_hat;
  float mxx = k.m_pp * p.x * p.x + 2.0f * k.m_pe * p.x * u.x + k.m_ee * u.x * u.x;
  float mxy = k.m_pp * p.x * p.y + k.m_pe * (p.x * u.y + p.y * u.x) + k.m_ee * u.x * u.y;
  float myy = k.m_pp * p.y * p.y + 2.0f * k.m_pe * p.y * u.y + k.m_ee * u.y * u.y;
  float hxx = 2.0f * ne.x * k.q.x + nc * (4.0f * mxx - k.i2);
  float hxy = ne.x * k.q.y + ne.y * k.q.x + nc * 4.0f * mxy;
  float hyy = 2.0f * ne.y * k.q.y + nc * (4.0f * myy - k.i2);
  t.hess = 2.0f * vec3(hxx, hxy, hyy);
  return t;
}

// Adds edge a -> b with weights w (rgb) and w1 (unit); edges that weigh nothing are not evaluated.
INLINE void ic_mesh_add_edge(INOUT(IcMeshSums) s, vec3 ra, vec3 rb, vec3 w, float w1) {
  if (w.x == 0.0f && w.y == 0.0f && w.z == 0.0f && w1 == 0.0f) return;
  IcEdgeTerms t = ic_edge_terms_local(ra, rb);
  // An edge whose line passes (nearly) through x has terms beyond float: it is left out rather
  // than poison the sums (NaN fails the comparison too).
  float size = abs(t.f) + abs(t.grad.x) + abs(t.grad.y) + abs(t.grad.z) + abs(t.hess.x) + abs(t.hess.y) + abs(t.hess.z);
  if (!(size < 1e30f)) return;
  s.e += vec4(w, w1) * t.f;
  s.grad_r += w.x * t.grad;
  s.grad_g += w.y * t.grad;
  s.grad_b += w.z * t.grad;
  s.grad_unit += w1 * t.grad;
  s.hess_r += w.x * t.hess;
  s.hess_g += w.y * t.hess;
  s.hess_b += w.z * t.hess;
  s.hess_unit += w1 * t.hess;
}

// A vertex of the mesh: position, radiance, distance (for "farthest") and whether it exists.
struct IcMeshVertex {
  vec3 p;
  vec3 l;
  float d;
  float present;  // 1 or 0
};

// Hit distances on the mesh: escaped rays at far_distance, and none nearer than far_distance/40000
// (the scene size / 2500, a tenth of the smallest record radius): geometry nearer than that is
// beyond what any record resolves, and it would overflow the edge terms' 1/h^5.
INLINE float ic_mesh_distance(float d, float far_distance) {
  return d >= k_ray_far ? far_distance : max(d, 2.5e-5f * far_distance);
}

INLINE IcMeshVertex ic_mesh_vertex_from(vec4 c, vec3 dir, float far_distance) {
  IcMeshVertex v;
  v.present = c.w == k_ic_no_sample ? 0.0f : 1.0f;
  v.d = ic_mesh_distance(max(c.w, 0.0f), far_distance);
  v.p = dir * v.d;
  v.l = vec3(c.x, c.y, c.z);
  return v;
}

// Vertex (j, k) for j in [0, m] (j = m: the horizon ring), k taken modulo n.
INLINE IcMeshVertex ic_mesh_vertex(uint j, uint k, uint m, uint n, float far_distance) {
  uint kk = k % n;
  if (j < m) return ic_mesh_vertex_from(ic_stratum(j, kk), ic_stratum_dir(j, kk), far_distance);
  vec3 d = ic_stratum_dir(m - 1u, kk);
  float h = length(vec2(d.x, d.y));
  vec3 flat_dir = h > 0.0f ? vec3(d.x / h, d.y / h, 0.0f) : vec3(1.0f, 0.0f, 0.0f);
  return ic_mesh_vertex_from(ic_stratum(m - 1u, kk), flat_dir, far_distance);
}

// The sector of ring 0 whose sample lies nearest the normal: the pole vertex's data.
INLINE uint ic_mesh_pole_sector(uint n) {
  uint best = 0u;
  float z = -1.0f;
  for (uint k = 0u; k < n; ++k) {
    float dz = ic_stratum_dir(0u, k).z;
    if (dz > z) {
      z = dz;
      best = k;
    }
  }
  return best;
}

INLINE IcMeshVertex ic_mesh_pole(uint pole_sector, float far_distance) {
  return ic_mesh_vertex_from(ic_stratum(0u, pole_sector), vec3(0.0f, 0.0f, 1.0f), far_distance);
}

// The farthest vertex's radiance (the first on ties), zero when a corner is missing; w its presence.
INLINE vec4 ic_mesh_triangle(IcMeshVertex a, IcMeshVertex b, IcMeshVertex c) {
  if (a.present * b.present * c.present == 0.0f) return vec4(0.0f);
  vec3 l = a.l;
  float d = a.d;
  if (b.d > d) {
    l = b.l;
    d = b.d;
  }
  if (c.d > d) l = c.l;
  return vec4(l, 1.0f);
}

// Triangle T1 (t = 0) or T2 (t = 1) of quad (j, k), k modulo n.
INLINE vec4 ic_mesh_quad_triangle(uint j, uint k, uint t, uint m, uint n, float far_distance) {
  IcMeshVertex a = ic_mesh_vertex(j, k, m, n, far_distance);
  IcMeshVertex d = ic_mesh_vertex(j + 1u, k + 1u, m, n, far_distance);
  if (t == 0u) return ic_mesh_triangle(a, ic_mesh_vertex(j + 1u, k, m, n, far_distance), d);
  return ic_mesh_triangle(a, d, ic_mesh_vertex(j, k + 1u, m, n, far_distance));
}

INLINE vec4 ic_mesh_fan(uint k, uint m, uint n, uint pole_sector, float far_distance) {
  return ic_mesh_triangle(ic_mesh_pole(pole_sector, far_distance), ic_mesh_vertex(0u, k, m, n, far_distance),
                          ic_mesh_vertex(0u, k + 1u, m, n, far_distance));
}

INLINE void ic_mesh_add_weighted(INOUT(IcMeshSums) s, vec3 ra, vec3 rb, vec4 plus, vec4 minus) {
  vec4 w = 0.5f * (plus - minus);
  ic_mesh_add_edge(s, ra, rb, vec3(w.x, w.y, w.z), w.w);
}

// The occlusion mesh's edges owned by quad (j, k), j in [0, m - 1] (header comment).
INLINE void ic_mesh_add_quad(INOUT(IcMeshSums) s, uint j, uint k, uint m, uint n, uint pole_sector,
                             float far_distance) {
  uint km = k + n - 1u;  // k - 1 modulo n
  IcMeshVertex a = ic_mesh_vertex(j, k, m, n, far_distance);
  IcMeshVertex b = ic_mesh_vertex(j, k + 1u, m, n, far_distance);
  IcMeshVertex c = ic_mesh_vertex(j + 1u, k, m, n, far_distance);
  IcMeshVertex d = ic_mesh_vertex(j + 1u, k + 1u, m, n, far_distance);
  vec4 t1 = ic_mesh_triangle(a, c, d);
  vec4 t2 = ic_mesh_triangle(a, d, b);
  ic_mesh_add_weighted(s, a.p, c.p, t1, ic_mesh_quad_triangle(j, km, 1u, m, n, far_distance));
  ic_mesh_add_weighted(s, a.p, d.p, t2, t1);
  vec4 inner = j > 0u ? ic_mesh_quad_triangle(j - 1u, k, 0u, m, n, far_distance)
                      : ic_mesh_fan(k, m, n, pole_sector, far_distance);
  ic_mesh_add_weighted(s, a.p, b.p, inner, t2);
  if (j + 1u == m) ic_mesh_add_weighted(s, c.p, d.p, t1, vec4(0.0f));
  if (j == 0u) {
    IcMeshVertex p = ic_mesh_pole(pole_sector, far_distance);
    ic_mesh_add_weighted(s, p.p, a.p, ic_mesh_fan(k, m, n, pole_sector, far_distance),
                         ic_mesh_fan(km, m, n, pole_sector, far_distance));
  }
}

// Stratum (j, k) as a patch of its own (radiometric and geometric Hessians): its cell's corners
// at its hit distance, radiance l (unit channel 1).
INLINE vec3 ic_cell_corner(float sin2, float turns, float d) {
  vec2 cs = cos_sin_turns(turns);
  float st = sqrt(sin2);
  float ct = sqrt(max(0.0f, 1.0f - sin2));
  return d * vec3(st * cs.x, st * cs.y, ct);
}

INLINE void ic_mesh_add_cell(INOUT(IcMeshSums) s, uint j, uint k, uint m, uint n, float far_distance) {
  vec4 c = ic_stratum(j, k);
  if (c.w == k_ic_no_sample) return;
  float d = ic_mesh_distance(c.w, far_distance);
  float lo = float(j) / float(m);
  float hi = float(j + 1u) / float(m);
  float p0 = float(k) / float(n);
  float p1 = float(k + 1u) / float(n);
  vec3 q0 = ic_cell_corner(lo, p0, d);
  vec3 q1 = ic_cell_corner(hi, p0, d);
  vec3 q2 = ic_cell_corner(hi, p1, d);
  vec3 q3 = ic_cell_corner(lo, p1, d);
  vec3 w = 0.5f * vec3(c.x, c.y, c.z);
  ic_mesh_add_edge(s, q0, q1, w, 0.5f);
  ic_mesh_add_edge(s, q1, q2, w, 0.5f);
  ic_mesh_add_edge(s, q2, q3, w, 0.5f);
  ic_mesh_add_edge(s, q3, q0, w, 0.5f);  // zero length in ring 0: skipped by ic_edge_integrals
}

// Adds stratum (j, k)'s share of the variant's sums (mode k_ic_hessian_*).
INLINE void ic_mesh_add_stratum(INOUT(IcMeshSums) s, uint mode, uint j, uint k, uint m, uint n, uint pole_sector,
                                float far_distance) {
  if (mode == k_ic_hessian_occlusion)
    ic_mesh_add_quad(s, j, k, m, n, pole_sector, far_distance);
  else
    ic_mesh_add_cell(s, j, k, m, n, far_distance);
}

// The triangle gradient as records store it: its tangent part. The mesh also gives dE/dn (the
// change moving off the surface), which W&H's has not; the gradient limit, the cap and the
// extrapolation take the full vector's length and offset, so a normal part would limit records
// by a change no surface point ever sees.
INLINE vec3 ic_mesh_tangent_gradient(vec3 g) { return vec3(g.x, g.y, 0.0f); }

// The relative tangent Hessian (xx, xy, yy) of E / E_mean for mean luminance `mean_y` of the
// strata with a sample (header comment); the geometric variant is already relative (unit radiance).
INLINE vec3 ic_mesh_relative_hessian(IcMeshSums s, uint mode, float mean_y) {
  if (mode == k_ic_hessian_geometric || !(mean_y > 0.0f)) return s.hess_unit / k_pi;
  vec3 hy = 0.2126f * s.hess_r + 0.7152f * s.hess_g + 0.0722f * s.hess_b;
  return (0.99f / mean_y) * hy / k_pi + (0.01f / k_pi) * s.hess_unit;
}

ICVK_END
#endif
