// ic_footprint.h: where a record can have weight on the screen. Its footprint, every point closer
// than a R_i to x_i (both metrics give weight 0 beyond), lies in the sphere of that radius, whose
// perspective projection is bounded per axis by the planes through the eye tangent to it.
// Used by the host's tile binning (src/ic/cache_build_steps.cpp).
#ifndef ICVK_SHARED_IC_FOOTPRINT_H
#define ICVK_SHARED_IC_FOOTPRINT_H
#include "prelude.h"
#include "types.h"

ICVK_BEGIN

// Range of x/z over the sphere of centre (x, z) and radius r seen from the origin looking along +z
// (the tangent slopes (x z -+ r sqrt(x^2 + z^2 - r^2)) / (z^2 - r^2)); requires z > r.
INLINE vec2 ic_sphere_slopes(float x, float z, float r) {
  float root = sqrt(max(0.0f, x * x + z * z - r * r));
  float den = z * z - r * r;
  return vec2((x * z - r * root) / den, (x * z + r * root) / den);
}

// Pixel rectangle (x0, y0, x1, y1), x1 and y1 exclusive, that the sphere (c, r) can cover; the
// whole image when the sphere reaches the plane of the eye.
INLINE vec4 ic_screen_bounds(FrameUniforms f, vec3 c, float r) {
  vec3 v = c - f.cam_position;
  float z = dot(v, f.cam_forward);
  vec4 whole = vec4(0.0f, 0.0f, float(f.width), float(f.height));
  if (z <= r * 1.001f + 1e-6f) return whole;
  vec2 sx = ic_sphere_slopes(dot(v, f.cam_right), z, r);
  vec2 sy = ic_sphere_slopes(dot(v, f.cam_up), z, r);
  float kx = 0.5f * float(f.width) / (f.cam_tan_half_fov * f.cam_aspect);
  float ky = 0.5f * float(f.height) / f.cam_tan_half_fov;
  // camera_direction: px = (sx / (tan * aspect) + 1) W / 2, py = (1 - sy / tan) H / 2; one pixel
  // of margin for rounding.
  vec4 b = vec4(0.5f * float(f.width) + sx.x * kx - 1.0f, 0.5f * float(f.height) - sy.y * ky - 1.0f,
                0.5f * float(f.width) + sx.y * kx + 1.0f, 0.5f * float(f.height) - sy.x * ky + 1.0f);
  return clamp(b, vec4(0.0f), vec4(float(f.width), float(f.height), float(f.width), float(f.height)));
}

ICVK_END
#endif
