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

// Width of the pixel's ray cone at distance t (Akenine-Möller et al., "Texture Level of Detail
// Strategies for Real-Time Ray Tracing", Ray Tracing Gems, 2019, ch. 20: spread angle
// 2 tan(fov/2) / height for primary rays, width = spread * t).
INLINE float camera_cone_width(FrameUniforms f, float t) { return f.cam_pixel_spread * t; }

ICVK_END
#endif
