// features.h: the scene-feature mask the shading code takes (from SceneFeatures; in the kernels
// from specialization constants, so unused code folds away).
#ifndef ICVK_SHARED_FEATURES_H
#define ICVK_SHARED_FEATURES_H
#include "prelude.h"

ICVK_BEGIN
const uint k_feature_sky = 1u;      // a non-zero uniform sky
const uint k_feature_lights = 2u;   // emissive triangles
const uint k_feature_normals = 4u;  // per-vertex shading normals
ICVK_END
#endif
