// scene_data.glsl: the shading-data texel buffer (shading normals, UVs, tangents, textures and
// texture blocks; render/scene_tables.cpp lays it out) and the accessor shared/textures.h reads it by.
#ifndef ICVK_LIB_SCENE_DATA_GLSL
#define ICVK_LIB_SCENE_DATA_GLSL
#include "shared/layout.h"

layout(binding = ICVK_BINDING_SHADING_NORMALS) uniform usamplerBuffer u_shading_normals;
uvec4 scene_data_texel(uint index) { return texelFetch(u_shading_normals, int(index)); }

#endif
