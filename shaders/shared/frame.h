// frame.h: orthonormal frames from a unit normal.
//
// Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin, "Building an Orthonormal Basis,
// Revisited", JCGT 6(1), 2017: branch-free apart from the sign, continuous except across z = 0,
// and accurate for normals at and near -z (Frisvad's original loses precision there).
#ifndef ICVK_SHARED_FRAME_H
#define ICVK_SHARED_FRAME_H
#include "prelude.h"

ICVK_BEGIN

// Tangent t and bitangent b such that (t, b, n) is a right-handed orthonormal basis.
INLINE void frame_from_normal(vec3 n, OUT(vec3) t, OUT(vec3) b) {
  float s = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (s + n.z);
  float c = n.x * n.y * a;
  t = vec3(1.0f + s * n.x * n.x * a, s * c, -s * n.x);
  b = vec3(c, s + n.y * n.y * a, -n.y);
}

INLINE vec3 frame_to_world(vec3 local, vec3 t, vec3 b, vec3 n) {
  return t * local.x + b * local.y + n * local.z;
}

INLINE vec3 frame_to_local(vec3 world, vec3 t, vec3 b, vec3 n) {
  return vec3(dot(world, t), dot(world, b), dot(world, n));
}

ICVK_END
#endif
