// rc_frames.h: the change from a radiance record's frame to a query point's, as the Euler angles
// rc_rotate.h turns coefficients by. Pure geometry: no accessors, so the host includes it freely.
#ifndef ICVK_SHARED_RC_FRAMES_H
#define ICVK_SHARED_RC_FRAMES_H
#include "prelude.h"

ICVK_BEGIN

// (cos alpha, sin alpha), beta, (cos gamma, sin gamma) of Q = R_z(alpha) R_y(beta) R_z(gamma), from
// Q's entries q_ab = (record axis a) . (query axis b), a, b in (t, b, n).
// `normal` is the query's normal in the record's frame.
struct RcEuler {
  vec2 alpha;
  float beta;
  vec2 gamma;
  vec3 normal;
};

INLINE RcEuler rc_euler(vec3 tr, vec3 br, vec3 nr, vec3 tq, vec3 bq, vec3 nq) {
  RcEuler e;
  float cb = clamp(dot(nr, nq), -1.0f, 1.0f);
  vec2 a = vec2(dot(tr, nq), dot(br, nq));  // sin beta (cos alpha, sin alpha)
  float sb = length(a);
  e.beta = atan(sb, cb);
  e.normal = vec3(a.x, a.y, cb);
  e.alpha = sb > 0.0f ? a / sb : vec2(1.0f, 0.0f);
  // gamma as (alpha + gamma) - alpha, the sum from the upper-left block of Q, which is
  // (1 + cos beta) (cos, sin)(alpha + gamma): well conditioned at small tilts, where alpha and
  // gamma alone are rounding noise (their errors then cancel, since T(beta) ~ I). Callers keep
  // beta below max_tilt < pi / 2, far from beta = pi where the block vanishes.
  vec2 sum = vec2(dot(tr, tq) + dot(br, bq), dot(br, tq) - dot(tr, bq));
  float ls = length(sum);
  vec2 s = ls > 0.0f ? sum / ls : vec2(1.0f, 0.0f);
  e.gamma = vec2(s.x * e.alpha.x + s.y * e.alpha.y, s.y * e.alpha.x - s.x * e.alpha.y);
  return e;
}

ICVK_END
#endif
