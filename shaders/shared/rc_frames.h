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
  vec2 a = vec2(dot(tr, nq), dot(br, nq));       // sin beta (cos alpha, sin alpha)
  vec2 g = vec2(-dot(nr, tq), dot(nr, bq));      // sin beta (cos gamma, sin gamma)
  float sb = length(a);
  e.beta = atan(sb, cb);
  e.normal = vec3(a.x, a.y, cb);
  if (sb > 1e-6f) {
    e.alpha = a / sb;
    e.gamma = g / max(length(g), 1e-30f);
  } else {  // no tilt: one turn about the normal, all of it in gamma
    e.alpha = vec2(1.0f, 0.0f);
    e.gamma = normalize(vec2(dot(tr, tq), dot(br, tq)));
  }
  return e;
}

ICVK_END
#endif
