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

#ifdef __cplusplus
// Invocations a tiled_pixel dispatch of a width x height image needs: whole 8x8 tiles
// (invocations past the image return at once).
INLINE uint64_t tiled_invocations(uint width, uint height) {
  return uint64_t((width + 7u) / 8u) * uint64_t((height + 7u) / 8u) * 64u;
}
#endif

ICVK_END
#endif
