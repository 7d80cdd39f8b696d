// ic_hessian_record.h: Hessian-based records (Schwarzhaupt et al. 2012; REFERENCE.md a.6), in two
// steps. The record kernel (and the CPU reference) writes a raw record: irradiance and gradients
// as for the split sphere, the translational gradient from the hit-point triangles when asked,
// the principal axes and eigenvalues of the relative tangent Hessian, and the irradiance Hessian
// per channel in those axes; no radii. The host then shapes it (ic_shape_hessian_record): radii
// from the eigenvalues for the error threshold, and the clamps. Shaping is cheap and needs no
// rays, so the record-budget mode re-shapes the same raw records for every threshold it tries.
//
// Radii. Over the ellipse the record serves, the error of its first-order prediction is about
// (1/2) D^T H' D for H' the relative Hessian (ic_hessian_mesh.h). Along principal axis k the
// total error over a disk of radius R is (pi/8) |lambda_k| R^4 (docs/hessian.md), so a per-axis
// threshold gives R_k = (eps_k / |lambda_k|)^(1/4): eps = IcPush::error, which the host sets to
// --ic-error times the squared scene size (the scene's scale then cancels: lambda ~ 1/length^2).
// Then, in Radiance's order (ambcomp.c doambient): the gradient limit R_k <= E / |grad E . axis_k|
// per channel, R_u <= R_v (axes swapped if the limit reversed them), the minimum radius, the
// aspect limit R_v <= max_aspect R_u, the maximum radius, and the gradient cap: the first-order
// change over the ellipse at most E, sqrt((g.u R_u)^2 + (g.v R_v)^2) <= E.
#ifndef ICVK_SHARED_IC_HESSIAN_RECORD_H
#define ICVK_SHARED_IC_HESSIAN_RECORD_H
#include "prelude.h"
#include "frame.h"
#include "ic_common.h"
#include "ic_gradients.h"
#include "ic_hessian.h"
#include "ic_hessian_mesh.h"
#include "types.h"

ICVK_BEGIN

// The tangent Hessian (xx, xy, yy) in the local frame re-expressed in the axes u = (c, s),
// v = (-s, c): (uu, uv, vv).
INLINE vec3 ic_rotate_hessian(vec3 h, vec2 u) {
  float c = u.x;
  float s = u.y;
  return vec3(c * c * h.x + 2.0f * c * s * h.y + s * s * h.z, -c * s * h.x + (c * c - s * s) * h.y + c * s * h.z,
              s * s * h.x - 2.0f * c * s * h.y + c * c * h.z);
}

// The raw record: `r` from ic_finish_record (run without the gradient cap; with
// k_ic_triangle_gradient its sums carried the mesh's gradient), the mesh sums of the variant
// `mode` (the geometric one when the hemisphere is black) and the mean luminance of the strata
// with a sample.
INLINE IcRecord ic_hessian_raw_record(IcRecord r, IcMeshSums s, uint mode, float mean_y, vec3 t, vec3 b) {
  IcEigen2 eig = ic_eigen_sym2(ic_mesh_relative_hessian(s, mode, mean_y));
  vec2 u = eig.axis0;
  r.axis_u = u.x * t + u.y * b;
  r.lambda_u = eig.values.x;
  r.lambda_v = eig.values.y;
  r.hess_r = ic_rotate_hessian(s.hess_r, u);
  r.hess_g = ic_rotate_hessian(s.hess_g, u);
  r.hess_b = ic_rotate_hessian(s.hess_b, u);
  r.radius = 0.0f;
  r.radius_v = 0.0f;
  r.radius_unclamped = 0.0f;
  r.radius_v_unclamped = 0.0f;
  r.radius_min = 0.0f;
  r.radius_max = 0.0f;
  r.level_flags = r.level_flags & k_ic_level_mask;
  if (mode == k_ic_hessian_geometric || !(mean_y > 0.0f)) r.level_flags |= k_ic_record_geometric;
  return r;
}

// The mesh variant a record sums: `hessian` (k_ic_hessian_*, none for the split sphere with W&H
// gradients), the geometric one when the hemisphere is black (mean luminance 0).
INLINE uint ic_mesh_mode(uint hessian, float mean_y) {
  if (hessian == k_ic_hessian_none) return k_ic_hessian_none;
  return mean_y > 0.0f ? hessian : k_ic_hessian_geometric;
}

// A record from the kernel's merged sums, as cache_sample.comp writes it and cpu_cache.cpp
// reproduces it: split-sphere records final (with triangle gradients when asked, replacing the
// W&H translational sums before the radius and its gradient limit), Hessian records raw (their
// gradients uncapped: the host caps them once it has the radii). `mesh` is read only when
// mode != k_ic_hessian_none.
INLINE IcRecord ic_record_from_sums(IcSums total, IcMeshSums mesh, uint mode, float mean_y, uint m, uint n,
                                    vec3 position, vec3 normal, vec3 t, vec3 b, float pixel_width, uint site,
                                    IcPush p) {
  if (p.metric == k_ic_metric_hessian) p.flags &= ~k_ic_gradient_cap;
  if (mode == k_ic_hessian_none) return ic_finish_record(total, m, n, position, normal, t, b, pixel_width, site, p);
  if ((p.flags & k_ic_triangle_gradient) != 0u) {
    total.trans_r = ic_mesh_tangent_gradient(mesh.grad_r);
    total.trans_g = ic_mesh_tangent_gradient(mesh.grad_g);
    total.trans_b = ic_mesh_tangent_gradient(mesh.grad_b);
  }
  IcRecord r = ic_finish_record(total, m, n, position, normal, t, b, pixel_width, site, p);
  if (p.metric == k_ic_metric_hessian) r = ic_hessian_raw_record(r, mesh, mode, mean_y, t, b);
  return r;
}

// R_k <= e / |g . axis| for one channel with light.
INLINE float ic_axis_gradient_limit(float radius, float e, vec3 g, vec3 axis) {
  float slope = abs(dot(g, axis));
  return e > 0.0f && slope * radius > e ? e / slope : radius;
}

INLINE vec3 ic_cap_gradient_ellipse(vec3 g, float e, vec3 u, vec3 v, float ru, float rv, INOUT(uint) flags) {
  float cu = dot(g, u) * ru;
  float cv = dot(g, v) * rv;
  float change = sqrt(cu * cu + cv * cv);
  if (change > e) {
    flags |= k_ic_record_gradient_capped;
    return change > 0.0f ? g * (max(e, 0.0f) / change) : g;
  }
  return g;
}

INLINE IcRecord ic_shape_hessian_record(IcRecord raw, IcPush p) {
  IcRecord r = raw;
  uint flags = raw.level_flags & (k_ic_level_mask | k_ic_record_geometric);
  float ru = ic_hessian_radius(raw.lambda_u, p.error, k_ray_far);
  float rv = ic_hessian_radius(raw.lambda_v, p.error, k_ray_far);
  vec3 u = raw.axis_u;
  vec3 v = cross(raw.normal, u);
  if ((p.flags & k_ic_gradient_limit) != 0u) {
    float ru0 = ru;
    float rv0 = rv;
    ru = ic_axis_gradient_limit(ru, raw.irradiance.x, raw.trans_grad_r, u);
    ru = ic_axis_gradient_limit(ru, raw.irradiance.y, raw.trans_grad_g, u);
    ru = ic_axis_gradient_limit(ru, raw.irradiance.z, raw.trans_grad_b, u);
    rv = ic_axis_gradient_limit(rv, raw.irradiance.x, raw.trans_grad_r, v);
    rv = ic_axis_gradient_limit(rv, raw.irradiance.y, raw.trans_grad_g, v);
    rv = ic_axis_gradient_limit(rv, raw.irradiance.z, raw.trans_grad_b, v);
    if (ru < ru0 || rv < rv0) flags |= k_ic_record_gradient_limited;
  }
  if (rv < ru) {
    // u' = v, v' = n x v = -u: (uu, uv, vv) becomes (vv, -uv, uu).
    float tr = ru;
    ru = rv;
    rv = tr;
    vec3 tu = u;
    u = v;
    v = -tu;
    r.hess_r = vec3(raw.hess_r.z, -raw.hess_r.y, raw.hess_r.x);
    r.hess_g = vec3(raw.hess_g.z, -raw.hess_g.y, raw.hess_g.x);
    r.hess_b = vec3(raw.hess_b.z, -raw.hess_b.y, raw.hess_b.x);
    r.lambda_u = raw.lambda_v;
    r.lambda_v = raw.lambda_u;
  }
  r.axis_u = u;
  IcRadius bounds = ic_radius_bounds(ru, raw.pixel_width, p);
  r.radius_unclamped = ru;
  r.radius_v_unclamped = rv;
  r.radius_min = bounds.lo;
  r.radius_max = bounds.hi;
  if (ru < bounds.lo || rv < bounds.lo) flags |= k_ic_record_min_clamped;
  ru = max(ru, bounds.lo);
  rv = max(rv, bounds.lo);
  if (rv > p.max_aspect * ru) {
    rv = p.max_aspect * ru;
    flags |= k_ic_record_aspect_clamped;
  }
  if (ru > bounds.hi || rv > bounds.hi) flags |= k_ic_record_max_clamped;
  ru = min(ru, bounds.hi);
  rv = min(rv, bounds.hi);
  r.radius = ru;
  r.radius_v = rv;
  if ((p.flags & k_ic_gradient_cap) != 0u) {
    r.trans_grad_r = ic_cap_gradient_ellipse(r.trans_grad_r, r.irradiance.x, u, v, ru, rv, flags);
    r.trans_grad_g = ic_cap_gradient_ellipse(r.trans_grad_g, r.irradiance.y, u, v, ru, rv, flags);
    r.trans_grad_b = ic_cap_gradient_ellipse(r.trans_grad_b, r.irradiance.z, u, v, ru, rv, flags);
  }
  r.level_flags = flags;
  return r;
}

ICVK_END
#endif
