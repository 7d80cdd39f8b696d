// ic_footprint.h: where a record can have weight on the screen. Its footprint, every point closer
// than a R_i to x_i (the split-sphere metrics give weight 0 beyond), lies in the sphere of that
// radius; a Hessian record's lies in the ellipsoid of semi-axes a R_u, a R_v, a R_u along u, v and
// its normal (ic_interpolate.h's ellipse distance). The perspective projection of either is bounded
// per axis by the planes through the eye tangent to it. Used by the host's tile binning
// (src/ic/cache_build_steps.cpp).
#ifndef ICVK_SHARED_IC_FOOTPRINT_H
#define ICVK_SHARED_IC_FOOTPRINT_H
#include "prelude.h"
#include "types.h"
#include "ic_common.h"

ICVK_BEGIN

// Range of x/z over the sphere of centre (x, z) and radius r seen from the origin looking along +z
// (the tangent slopes (x z -+ r sqrt(x^2 + z^2 - r^2)) / (z^2 - r^2)); requires z > r.
INLINE vec2 ic_sphere_slopes(float x, float z, float r) {
  float root = sqrt(max(0.0f, x * x + z * z - r * r));
  float den = z * z - r * r;
  return vec2((x * z - r * root) / den, (x * z + r * root) / den);
}

// The same for the ellipsoid {c + M s : |s| <= 1} with, along the two camera axes x and z,
// A = sum_i M_xi^2, B = sum_i M_xi M_zi, D = sum_i M_zi^2: the plane x = k z touches it where
// (x - k z)^2 = A - 2 k B + k^2 D (|M^T h| = |h . c| for the plane's normal h = (1, -k)), i.e.
// k^2 (z^2 - D) - 2 k (x z - B) + (x^2 - A) = 0; requires z^2 > D. A sphere (A = D = r^2, B = 0)
// gives ic_sphere_slopes.
INLINE vec2 ic_ellipsoid_slopes(float x, float z, float a, float b, float d) {
  float p = x * z - b;
  float den = z * z - d;
  float root = sqrt(max(0.0f, p * p - den * (x * x - a)));
  return vec2((p - root) / den, (p + root) / den);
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

// Pixel rectangle of the ellipsoid centred at c with semi-axis vectors m0, m1, m2 (world space).
INLINE vec4 ic_screen_bounds_ellipsoid(FrameUniforms f, vec3 c, vec3 m0, vec3 m1, vec3 m2) {
  vec3 v = c - f.cam_position;
  float z = dot(v, f.cam_forward);
  // The camera-space components of the semi-axes.
  vec3 mx = vec3(dot(m0, f.cam_right), dot(m1, f.cam_right), dot(m2, f.cam_right));
  vec3 my = vec3(dot(m0, f.cam_up), dot(m1, f.cam_up), dot(m2, f.cam_up));
  vec3 mz = vec3(dot(m0, f.cam_forward), dot(m1, f.cam_forward), dot(m2, f.cam_forward));
  float d = dot(mz, mz);
  vec4 whole = vec4(0.0f, 0.0f, float(f.width), float(f.height));
  if (z <= 0.0f || z * z <= d * 1.002f + 1e-12f) return whole;
  vec2 sx = ic_ellipsoid_slopes(dot(v, f.cam_right), z, dot(mx, mx), dot(mx, mz), d);
  vec2 sy = ic_ellipsoid_slopes(dot(v, f.cam_up), z, dot(my, my), dot(my, mz), d);
  float kx = 0.5f * float(f.width) / (f.cam_tan_half_fov * f.cam_aspect);
  float ky = 0.5f * float(f.height) / f.cam_tan_half_fov;
  vec4 b = vec4(0.5f * float(f.width) + sx.x * kx - 1.0f, 0.5f * float(f.height) - sy.y * ky - 1.0f,
                0.5f * float(f.width) + sx.y * kx + 1.0f, 0.5f * float(f.height) - sy.x * ky + 1.0f);
  return clamp(b, vec4(0.0f), vec4(float(f.width), float(f.height), float(f.width), float(f.height)));
}

// The screen tiles (x0, y0, x1, y1, inclusive) that record r's footprint a R can reach in a grid
// of tiles_x x tiles_y tiles of k_ic_tile_size pixels: circles (split sphere) by their sphere,
// ellipses (Hessian records) by their ellipsoid. x0 > x1 when it reaches none (off screen, or a
// radius that is not a number: such a record has no weight anywhere). The cache binning's rule on
// the GPU (cache_bin.comp) and the CPU (src/ic/cache_build_steps.cpp bin_records).
INLINE uvec4 ic_record_tile_rect(FrameUniforms f, float accuracy, IcRecord r, uint tiles_x, uint tiles_y) {
  vec4 px = r.radius_v == r.radius
                ? ic_screen_bounds(f, r.position, accuracy * r.radius)
                : ic_screen_bounds_ellipsoid(f, r.position, accuracy * r.radius * r.axis_u,
                                             accuracy * r.radius_v * cross(r.normal, r.axis_u),
                                             accuracy * r.radius * r.normal);
  if (!(px.z > px.x && px.w > px.y)) return uvec4(1u, 1u, 0u, 0u);
  // x1, y1 are exclusive: the last pixel is ceil(x1) - 1.
  uint ts = k_ic_tile_size;
  return uvec4(uint(px.x) / ts, uint(px.y) / ts, min(tiles_x - 1u, uint(max(ceil(px.z) - 1.0f, 0.0f)) / ts),
               min(tiles_y - 1u, uint(max(ceil(px.w) - 1.0f, 0.0f)) / ts));
}

ICVK_END
#endif
