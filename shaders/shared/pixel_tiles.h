// pixel_tiles.h: the order in which per-pixel kernels visit pixels.
#ifndef ICVK_SHARED_PIXEL_TILES_H
#define ICVK_SHARED_PIXEL_TILES_H
#include "prelude.h"

ICVK_BEGIN

// Pixels are visited in 8x8 tiles (one 64-invocation workgroup each) so neighbouring rays run
// together; `tiles_x` = ceil(width / 8).
INLINE uvec2 tiled_pixel(uint invocation, uint tiles_x) {
  uint tile = invocation / 64u;
  uint within = invocation % 64u;
  return uvec2((tile % tiles_x) * 8u + within % 8u, (tile / tiles_x) * 8u + within / 8u);
}

ICVK_END
#endif
