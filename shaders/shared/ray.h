// ray.h: ray set-up shared by traversal, and robust ray origins.
#ifndef ICVK_SHARED_RAY_H
#define ICVK_SHARED_RAY_H
#include "prelude.h"

ICVK_BEGIN

// A ray prepared once for every box and triangle test of one traversal.
// The "no limit" ray length: a closest hit past it (or none) has escaped to the sky, and the
// G-buffer stores it as the depth of a miss.
const float k_ray_far = 1e30f;

struct PreparedRay {
  vec3 origin;
  vec3 dir;
  vec3 inv_dir;  // 1/dir with zero components replaced by +-1e-30 so box tests never see 0*inf
  float tmin;
  // Watertight triangle test (Woop, Benthin, Wald, JCGT 2(1), 2013, sec. 3): kz is the axis of the
  // largest |dir| component, (kx, ky) the others swapped to keep the winding when dir[kz] < 0;
  // shear = (Sx, Sy, Sz) maps the ray to +z with unit length along it.
  int kx;
  int ky;
  int kz;
  vec3 shear;
};

INLINE float nonzero(float x) {
  const float tiny = 1e-30f;
  return abs(x) < tiny ? (x < 0.0f ? -tiny : tiny) : x;
}

INLINE PreparedRay prepare_ray(vec3 origin, vec3 dir, float tmin) {
  PreparedRay r;
  r.origin = origin;
  r.dir = dir;
  r.inv_dir = vec3(1.0f / nonzero(dir.x), 1.0f / nonzero(dir.y), 1.0f / nonzero(dir.z));
  r.tmin = tmin;
  vec3 a = abs(dir);
  int kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  int kx = kz == 2 ? 0 : kz + 1;
  int ky = kx == 2 ? 0 : kx + 1;
  if (dir[kz] < 0.0f) {
    int swap = kx;
    kx = ky;
    ky = swap;
  }
  r.kx = kx;
  r.ky = ky;
  r.kz = kz;
  float dz = dir[kz];
  r.shear = vec3(dir[kx] / dz, dir[ky] / dz, 1.0f / dz);
  return r;
}

// Moves a surface point off its surface along the geometric normal n (facing the side the new
// ray leaves from) by a few hundred ulps of its coordinates, so the new ray cannot hit the same
// surface again yet starts well inside any wall thicker than that (Wächter and Binder, "A Fast and
// Robust Method for Avoiding Self-Intersection", Ray Tracing Gems, 2019, ch. 6). Near the origin,
// where ulps are tiny, a fixed float offset takes over.
INLINE float offset_coordinate(float p, float n) {
  const float origin_band = 1.0f / 32.0f;
  const float float_scale = 1.0f / 65536.0f;
  const float int_scale = 256.0f;
  if (abs(p) < origin_band) return p + float_scale * n;
  int step = int(int_scale * n);
  return intBitsToFloat(floatBitsToInt(p) + (p < 0.0f ? -step : step));
}

INLINE vec3 offset_ray_origin(vec3 p, vec3 n) {
  return vec3(offset_coordinate(p.x, n.x), offset_coordinate(p.y, n.y), offset_coordinate(p.z, n.z));
}

ICVK_END
#endif
