// rc_rotate.h: the light a radiance record reflects at a query point whose frame differs from the
// record's (docs/radiance-cache.md, "Frames"). The same code on the GPU and the CPU.
//
// The record holds g (L cos, hsh.h) in its frame F_r; the query needs g in its own frame F_q:
// g_q(w) = g(Q w) with Q = F_r^T F_q, which takes query-local to record-local directions. Q is
// split into Euler angles, Q = R_z(alpha) R_y(beta) R_z(gamma), so that
//   coefficients of g_q = Z(-gamma) T(beta) Z(-alpha) mu,
// Z the exact turns about the normal (hsh_rotate_z) and T(beta) the re-projection of a function
// tilted by beta about y onto the other hemisphere's harmonics,
//   T(beta)_ij = integral over the hemisphere of H_i(w) H_j(R_y(beta) w) [R_y(beta) w above],
// tabulated on the host (src/rc/hsh_rotation.cpp) at evenly spaced tilts and read linearly in
// between: it is the brute-force re-projection of each basis function, once, instead of per query.
// A tilt about y keeps functions even or odd in phi, so T is two blocks: the m >= 0 functions
// (rc_even_index) and the m < 0 ones (rc_odd_index). The last turn, Z(-gamma), folds into the
// BSDF: its coefficients at the query's phi_o are those of the table turned by phi_o + gamma.
//
// Before turning, the record's coefficients of L cos theta_r become those of L cos theta_q, the
// query's cosine: with n the query's normal in the record's frame, L (w . n) = n_x L w_x +
// n_y L w_y + n_z L w_z, and the record's rotational gradients are the coefficients of L w_x and
// L w_y (rc_record.h), so this step is exact on the record's hemisphere; T's integral keeps only
// the part above the query's horizon, where w . n > 0.
//
// The includer defines float rc_tilt_entry(uint index), and vec3 rc_record_trans_x(uint record,
// uint index), rc_record_trans_y, rc_record_rot_x and rc_record_rot_y (the record's gradients),
// besides rc_bsdf.h's accessors: slice s
// (tilt s / (samples - 1) max_tilt) of a table at `base` holds the even block (E x E, row-major,
// E = rc_even_count(order)) then the odd block (O x O, O = rc_odd_count(order)).
#ifndef ICVK_SHARED_RC_ROTATE_H
#define ICVK_SHARED_RC_ROTATE_H
#include "prelude.h"
#include "hsh.h"
#include "rc_bsdf.h"
#include "rc_frames.h"
#include "rc_layout.h"

ICVK_BEGIN

// Coefficient `index` of L cos theta_q in the record's frame at the query (n: the query's normal
// there; offset: the query's position less the record's, along the record's tangent and
// bitangent): mu extrapolated by its translational gradients, then the cosine changed. The
// gradients are capped as rc_splat.comp asks (RcGradientCap; none: rc_no_gradient_cap()).
struct RcGradientCap {
  vec3 scale;         // per channel, every coefficient's gradient times this
  vec3 max_gradient;  // then each one's length at most this, per channel
};
INLINE RcGradientCap rc_no_gradient_cap() {
  RcGradientCap c;
  c.scale = vec3(1.0f);
  c.max_gradient = vec3(3.0e38f);
  return c;
}
INLINE vec3 rc_cosine_mu(uint record, uint index, vec3 n, vec2 offset, RcGradientCap cap) {
  vec3 gx = rc_record_trans_x(record, index) * cap.scale;
  vec3 gy = rc_record_trans_y(record, index) * cap.scale;
  vec3 len = sqrt(gx * gx + gy * gy);
  vec3 m = cap.max_gradient;
  vec3 scale = vec3(len.x > m.x ? m.x / len.x : 1.0f, len.y > m.y ? m.y / len.y : 1.0f, len.z > m.z ? m.z / len.z : 1.0f);
  vec3 mu = rc_record_mu(record, index) + (gx * offset.x + gy * offset.y) * scale;
  return mu * n.z + rc_record_rot_x(record, index) * n.x + rc_record_rot_y(record, index) * n.y;
}

// Coefficient (l, m) of Z(-alpha) applied to rc_cosine_mu.
INLINE vec3 rc_turned_mu(uint record, int l, int m, vec2 cs_m, vec3 n, vec2 offset, RcGradientCap cap) {
  if (m == 0) return rc_cosine_mu(record, hsh_index(l, 0), n, offset, cap);
  int am = abs(m);
  vec3 c = rc_cosine_mu(record, hsh_index(l, am), n, offset, cap);
  vec3 s = rc_cosine_mu(record, hsh_index(l, -am), n, offset, cap);
  // The turn by -alpha: (c, s) -> (c cos + s sin, -c sin + s cos) of m alpha.
  return m > 0 ? c * cs_m.x + s * cs_m.y : s * cs_m.x - c * cs_m.y;
}

// L_o at a query point (wo in the query's frame) from a record whose frame is e away and whose
// position is `offset` away in its tangent plane (rc_cosine_mu, with its gradient cap).
INLINE vec3 rc_reflected_rotated(RcBsdfTable t, RcTiltTable r, RcLobe lobe, vec3 wo, uint record, RcEuler e,
                                 vec2 offset, RcGradientCap cap) {
  if (wo.z <= 0.0f) return vec3(0.0f);
  int n = int(t.order);
  vec3 sp = rc_slice_position(t, lobe.roughness);
  vec3 cp = rc_cos_position(t, wo.z);
  // The BSDF turned by phi_o + gamma.
  vec2 eo = hsh_azimuth(wo);
  vec2 turn = hsh_turn(eo, e.gamma);
  // Tilt slices either side of beta (beyond max_tilt, the last: callers keep beta below it).
  float x = r.samples > 1u && r.max_tilt > 0.0f ? clamp(e.beta / r.max_tilt, 0.0f, 1.0f) * float(r.samples - 1u) : 0.0f;
  uint s0 = uint(min(floor(x), float(r.samples - 1u)));
  uint s1 = min(s0 + 1u, r.samples - 1u);
  float f = x - float(s0);
  // The tilt table is of the records' order r.order (>= t.order, the material's): T's rows are the
  // material's coefficients, its columns all the record's, so no record coefficient is dropped.
  int nr = int(r.order);
  uint size = rc_tilt_slice_size(r.order);
  uint ne = rc_even_count(r.order), no = rc_odd_count(r.order);
  // Z(-alpha) of the query-cosine coefficients, once per coefficient (by hsh_index), not once per
  // matrix entry.
  vec3 u[k_hsh_max_count];
  for (int m = 0; m < nr; ++m) {
    vec2 cm = hsh_multiple_angle(e.alpha, m);
    for (int l = m; l < nr; ++l) {
      u[hsh_index(l, m)] = rc_turned_mu(record, l, m, cm, e.normal, offset, cap);
      if (m > 0) u[hsh_index(l, -m)] = rc_turned_mu(record, l, -m, cm, e.normal, offset, cap);
    }
  }
  vec3 sum = vec3(0.0f);
  for (int mi = 0; mi < n; ++mi) {
    vec2 ci = hsh_multiple_angle(turn, mi);
    for (int li = mi; li < n; ++li) {
      vec3 fb = rc_bsdf_coefficient(t, sp, cp, rc_even_index(li, mi), lobe);
      // f's cos-type coefficient (li, mi) is fb cos(mi turn), its sin-type (li, -mi) fb sin.
      vec3 acc_even = vec3(0.0f);
      vec3 acc_odd = vec3(0.0f);
      uint row_e = rc_even_index(li, mi);
      for (int mj = 0; mj < nr; ++mj) {
        for (int lj = mj; lj < nr; ++lj) {
          uint ie = row_e * ne + rc_even_index(lj, mj);
          float te = mix(rc_tilt_entry(r.base + s0 * size + ie), rc_tilt_entry(r.base + s1 * size + ie), f);
          acc_even += te * u[hsh_index(lj, mj)];
          if (mi > 0 && mj > 0) {
            uint io = rc_odd_index(li, -mi) * no + rc_odd_index(lj, -mj) + ne * ne;
            float to = mix(rc_tilt_entry(r.base + s0 * size + io), rc_tilt_entry(r.base + s1 * size + io), f);
            acc_odd += to * u[hsh_index(lj, -mj)];
          }
        }
      }
      sum += fb * (acc_even * ci.x + acc_odd * ci.y);
    }
  }
  return sum;
}

ICVK_END
#endif
