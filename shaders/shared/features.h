// features.h: the scene-feature mask the shading code takes (from SceneFeatures; in the kernels
// from specialization constants, so unused code folds away).
#ifndef ICVK_SHARED_FEATURES_H
#define ICVK_SHARED_FEATURES_H
#include "prelude.h"

ICVK_BEGIN
const uint k_feature_sky = 1u;      // a non-zero uniform sky
const uint k_feature_lights = 2u;   // emissive triangles
const uint k_feature_normals = 4u;  // per-vertex shading normals
// The glossy lobes triangles use (shared/bsdf.h): each compiles in only when present.
const uint k_feature_conductor = 8u;
const uint k_feature_plastic = 16u;
const uint k_feature_phong = 32u;
const uint k_feature_glossy = 56u;  // any of the three
const uint k_feature_textures = 64u;      // some material samples a texture (UVs are read)
const uint k_feature_normal_maps = 128u;  // some material has a normal map (tangents are read)
// Participating media (shared/media.h). Declared only where it is read (the host, and kernels
// built with ICVK_MEDIA): glslang keeps an unused global constant, and a scene without media must
// run the SPIR-V it ran before.
#if defined(__cplusplus) || defined(ICVK_MEDIA)
const uint k_feature_media = 256u;
const uint k_feature_media_grid = 512u;  // some medium has a density grid (heterogeneous)
#endif
ICVK_END
#endif
