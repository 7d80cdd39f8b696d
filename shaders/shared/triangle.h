// triangle.h: the watertight ray-triangle test (Woop, Benthin, Wald, "Watertight Ray/Triangle
// Intersection", JCGT 2(1), 2013). Edges shared by two triangles give bit-exact opposite edge
// functions, so a ray through a shared edge or vertex hits at least one of them: no cracks.
// The single-precision fallback the paper does in double is left out: an edge function of exactly
// 0 counts as inside for both triangles, which can double-hit an edge but never leaks.
#ifndef ICVK_SHARED_TRIANGLE_H
#define ICVK_SHARED_TRIANGLE_H
#include "prelude.h"
#include "ray.h"

ICVK_BEGIN

// v[k] by selects: a dynamic vector index can become a memory round trip on SIMD-across-lanes
// drivers (lavapipe).
INLINE float component(vec3 v, int k) { return k == 0 ? v.x : (k == 1 ? v.y : v.z); }

// Returns true for a hit with r.tmin < t <= t_max (callers break ties at t_max), and then t and the barycentric weights b1, b2 of
// v1 and v2 (v0's is 1 - b1 - b2). Both faces hit.
INLINE bool intersect_triangle(PreparedRay r, vec3 v0, vec3 v1, vec3 v2, float t_max, OUT(float) t,
                               OUT(float) b1, OUT(float) b2) {
  vec3 a = v0 - r.origin;
  vec3 b = v1 - r.origin;
  vec3 c = v2 - r.origin;
  float a_z = component(a, r.kz);
  float b_z = component(b, r.kz);
  float c_z = component(c, r.kz);
  // `precise` in GLSL: no fused multiply-add, so the shared-edge functions stay exact negations.
  PRECISE float ax = component(a, r.kx) - r.shear.x * a_z;
  PRECISE float ay = component(a, r.ky) - r.shear.y * a_z;
  PRECISE float bx = component(b, r.kx) - r.shear.x * b_z;
  PRECISE float by = component(b, r.ky) - r.shear.y * b_z;
  PRECISE float cx = component(c, r.kx) - r.shear.x * c_z;
  PRECISE float cy = component(c, r.ky) - r.shear.y * c_z;
  PRECISE float u = cx * by - cy * bx;
  PRECISE float v = ax * cy - ay * cx;
  PRECISE float w = bx * ay - by * ax;
  t = 0.0f;
  b1 = 0.0f;
  b2 = 0.0f;
  if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return false;
  float det = u + v + w;
  if (det == 0.0f) return false;
  float az = r.shear.z * a_z;
  float bz = r.shear.z * b_z;
  float cz = r.shear.z * c_z;
  float inv_det = 1.0f / det;
  float tt = (u * az + v * bz + w * cz) * inv_det;
  if (!(tt > r.tmin && tt <= t_max)) return false;
  t = tt;
  b1 = v * inv_det;
  b2 = w * inv_det;
  return true;
}

ICVK_END
#endif
