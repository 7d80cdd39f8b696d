// scene_features.glsl: the scene-feature specialization constants (the host sets them from the
// scene's k_feature_* mask), so that a kernel compiles only the lobes, textures and lights a scene
// uses.
#ifndef ICVK_LIB_SCENE_FEATURES_GLSL
#define ICVK_LIB_SCENE_FEATURES_GLSL
#include "shared/features.h"
#include "shared/layout.h"

layout(constant_id = ICVK_SPEC_HAS_SKY) const bool c_has_sky = false;
layout(constant_id = ICVK_SPEC_HAS_LIGHTS) const bool c_has_lights = false;
layout(constant_id = ICVK_SPEC_HAS_NORMALS) const bool c_has_normals = false;
layout(constant_id = ICVK_SPEC_HAS_CONDUCTOR) const bool c_has_conductor = false;
layout(constant_id = ICVK_SPEC_HAS_PLASTIC) const bool c_has_plastic = false;
layout(constant_id = ICVK_SPEC_HAS_PHONG) const bool c_has_phong = false;
layout(constant_id = ICVK_SPEC_HAS_TEXTURES) const bool c_has_textures = false;
layout(constant_id = ICVK_SPEC_HAS_NORMAL_MAPS) const bool c_has_normal_maps = false;
#ifdef ICVK_MEDIA
layout(constant_id = ICVK_SPEC_HAS_MEDIA_GRID) const bool c_has_media_grid = false;
#endif
// The feature mask the shared code takes (k_feature_* in shared/features.h).
const uint c_features = (c_has_sky ? k_feature_sky : 0u) | (c_has_lights ? k_feature_lights : 0u) |
                        (c_has_normals ? k_feature_normals : 0u) | (c_has_conductor ? k_feature_conductor : 0u) |
                        (c_has_plastic ? k_feature_plastic : 0u) | (c_has_phong ? k_feature_phong : 0u) |
                        (c_has_textures ? k_feature_textures : 0u) | (c_has_normal_maps ? k_feature_normal_maps : 0u)
#ifdef ICVK_MEDIA
                        | k_feature_media  // a media kernel runs only for a scene with media
                        | (c_has_media_grid ? k_feature_media_grid : 0u)
#endif
                        ;

#endif
