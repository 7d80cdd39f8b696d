// scene_shading.glsl: everything a shading kernel reads about the scene (BVH, shading normals,
// materials, lights, frame constants) and the scene-feature specialization constants.
#ifndef ICVK_LIB_SCENE_SHADING_GLSL
#define ICVK_LIB_SCENE_SHADING_GLSL
#include "shared/features.h"
#include "shared/layout.h"
#include "shared/types.h"

layout(binding = ICVK_BINDING_BVH_NODES) uniform usamplerBuffer u_bvh_nodes;
layout(binding = ICVK_BINDING_BVH_TRIANGLES) uniform usamplerBuffer u_bvh_triangles;
layout(binding = ICVK_BINDING_SHADING_NORMALS) uniform usamplerBuffer u_shading_normals;
layout(std430, binding = ICVK_BINDING_MATERIALS) readonly buffer Materials { GpuMaterial materials[]; };
layout(std430, binding = ICVK_BINDING_LIGHTS) readonly buffer Lights { GpuLight lights[]; };
layout(std140, binding = ICVK_BINDING_FRAME) uniform Frame { FrameUniforms frame; };

layout(constant_id = ICVK_SPEC_HAS_SKY) const bool c_has_sky = false;
layout(constant_id = ICVK_SPEC_HAS_LIGHTS) const bool c_has_lights = false;
layout(constant_id = ICVK_SPEC_HAS_NORMALS) const bool c_has_normals = false;
layout(constant_id = ICVK_SPEC_HAS_CONDUCTOR) const bool c_has_conductor = false;
layout(constant_id = ICVK_SPEC_HAS_PLASTIC) const bool c_has_plastic = false;
layout(constant_id = ICVK_SPEC_HAS_PHONG) const bool c_has_phong = false;
layout(constant_id = ICVK_SPEC_HAS_TEXTURES) const bool c_has_textures = false;
layout(constant_id = ICVK_SPEC_HAS_NORMAL_MAPS) const bool c_has_normal_maps = false;
// The feature mask the shared code takes (k_feature_* in shared/features.h).
const uint c_features = (c_has_sky ? k_feature_sky : 0u) | (c_has_lights ? k_feature_lights : 0u) |
                        (c_has_normals ? k_feature_normals : 0u) | (c_has_conductor ? k_feature_conductor : 0u) |
                        (c_has_plastic ? k_feature_plastic : 0u) | (c_has_phong ? k_feature_phong : 0u) |
                        (c_has_textures ? k_feature_textures : 0u) | (c_has_normal_maps ? k_feature_normal_maps : 0u);

uvec4 bvh_node_texel(uint index) { return texelFetch(u_bvh_nodes, int(index)); }
uvec4 bvh_triangle_texel(uint index) { return texelFetch(u_bvh_triangles, int(index)); }
uvec4 scene_data_texel(uint index) { return texelFetch(u_shading_normals, int(index)); }
GpuMaterial scene_material(uint id) { return materials[id]; }
GpuLight scene_light(uint index) { return lights[index]; }

#include "shared/path_tracer.h"
#endif
