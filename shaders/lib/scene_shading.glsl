// scene_shading.glsl: everything a shading kernel reads about the scene (BVH, shading normals,
// materials, lights, frame constants) and the scene-feature specialization constants.
#ifndef ICVK_LIB_SCENE_SHADING_GLSL
#define ICVK_LIB_SCENE_SHADING_GLSL
#include "shared/features.h"
#include "shared/layout.h"
#include "shared/types.h"

layout(binding = ICVK_BINDING_BVH_NODES) uniform usamplerBuffer u_bvh_nodes;
layout(binding = ICVK_BINDING_BVH_TRIANGLES) uniform usamplerBuffer u_bvh_triangles;
#include "lib/scene_data.glsl"
layout(std430, binding = ICVK_BINDING_MATERIALS) readonly buffer Materials { GpuMaterial materials[]; };
layout(std430, binding = ICVK_BINDING_LIGHTS) readonly buffer Lights { GpuLight lights[]; };
layout(std140, binding = ICVK_BINDING_FRAME) uniform Frame { FrameUniforms frame; };

#include "lib/scene_features.glsl"

uvec4 bvh_node_texel(uint index) { return texelFetch(u_bvh_nodes, int(index)); }
uvec4 bvh_triangle_texel(uint index) { return texelFetch(u_bvh_triangles, int(index)); }
GpuMaterial scene_material(uint id) { return materials[id]; }
GpuLight scene_light(uint index) { return lights[index]; }

#include "shared/path_tracer.h"
#endif
