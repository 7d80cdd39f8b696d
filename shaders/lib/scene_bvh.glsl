// scene_bvh.glsl: the scene's BVH as uniform texel buffers, and the shared traversal
// (shared/bvh_traverse.h) compiled against them.
#ifndef ICVK_LIB_SCENE_BVH_GLSL
#define ICVK_LIB_SCENE_BVH_GLSL
#include "shared/layout.h"

layout(binding = ICVK_BINDING_BVH_NODES) uniform usamplerBuffer u_bvh_nodes;
layout(binding = ICVK_BINDING_BVH_TRIANGLES) uniform usamplerBuffer u_bvh_triangles;

uvec4 bvh_node_texel(uint index) { return texelFetch(u_bvh_nodes, int(index)); }
uvec4 bvh_triangle_texel(uint index) { return texelFetch(u_bvh_triangles, int(index)); }

#include "shared/bvh_traverse.h"
#endif
