// camera.h: the pinhole camera's rays and their cone widths.
#ifndef ICVK_SHARED_CAMERA_H
#define ICVK_SHARED_CAMERA_H
#include "prelude.h"
#include "types.h"

ICVK_BEGIN

// Unit direction through image point (px, py) in pixels from the top-left corner (a pixel's centre
// is at +0.5).
INLINE vec3 camera_direction(FrameUniforms f, float px, float py) {
  float sx = (2.0f * px / float(f.width) - 1.0f) * f.cam_tan_half_fov * f.cam_aspect;
  float sy = (1.0f - 2.0f * py / float(f.height)) * f.cam_tan_half_fov;
  return normalize(f.cam_forward + sx * f.cam_right + sy * f.cam_up);
}

// The inverse: the image point (pixels from the top-left) world point p projects to, and whether
// it lies in front of the eye.
INLINE bool camera_project(FrameUniforms f, vec3 p, OUT(vec2) px) {
  vec3 v = p - f.cam_position;
  float z = dot(v, f.cam_forward);
  px = vec2(0.0f);
  if (!(z > 1e-6f)) return false;
  float sx = dot(v, f.cam_right) / (z * f.cam_tan_half_fov * f.cam_aspect);
  float sy = dot(v, f.cam_up) / (z * f.cam_tan_half_fov);
  px = vec2((sx + 1.0f) * 0.5f * float(f.width), (1.0f - sy) * 0.5f * float(f.height));
  return true;
}

// Width of the pixel's ray cone at distance t (Akenine-Möller et al., "Texture Level of Detail
// Strategies for Real-Time Ray Tracing", Ray Tracing Gems, 2019, ch. 20: spread angle
// 2 tan(fov/2) / height for primary rays, width = spread * t).
INLINE float camera_cone_width(FrameUniforms f, float t) { return f.cam_pixel_spread * t; }

ICVK_END
#endif
