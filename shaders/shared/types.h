// types.h: every struct that crosses the CPU/GPU boundary (buffer elements and push-constant
// blocks), defined once from a field list (see ICVK_STRUCT in prelude.h).
//
// std430 rules kept by hand and checked twice (static_asserts in src/util/gpu_layout.cpp and the
// GPU layout probe): vec4/uvec4 fields sit at multiples of 16; a vec3 is always followed by a
// scalar; no mat3; every struct's size is a multiple of 16 so arrays of it have no tail padding.
//
// ICVK_ALL_STRUCTS lists every shared struct; adding a struct there puts it under the layout
// probe. Later issues add the scene, BVH, record and material structs here.
#ifndef ICVK_SHARED_TYPES_H
#define ICVK_SHARED_TYPES_H
#include "prelude.h"

ICVK_BEGIN

// Push constants of the unit-dispatch test kernels (shaders/tests/).
#define ICVK_FIELDS_UnitDispatchParams(F) \
  F(uint, count)                          \
  F(uint, seed)                           \
  F(uint, param0)                         \
  F(uint, param1)                         \
  F(vec4, fparams)
ICVK_STRUCT(UnitDispatchParams)

// One hemisphere sample as the sampling probe writes it: xyz direction, w density.
#define ICVK_FIELDS_DirectionSample(F) F(vec4, direction_pdf)
ICVK_STRUCT(DirectionSample)

// An orthonormal frame as the frame probe writes it (w components unused).
#define ICVK_FIELDS_FrameSample(F) \
  F(vec4, tangent)                 \
  F(vec4, bitangent)               \
  F(vec4, normal)
ICVK_STRUCT(FrameSample)

// A struct that exercises every std430 case the probe must see: scalars after a vec3, a vec2 at an
// 8-byte offset, integer vectors. It exists so that the probe machinery itself is tested.
#define ICVK_FIELDS_LayoutCanary(F) \
  F(vec3, v3)                       \
  F(float, after_v3)                \
  F(vec2, v2)                       \
  F(int, i)                         \
  F(uint, u)                        \
  F(ivec4, iv4)                     \
  F(uvec2, uv2)                     \
  F(vec2, v2b)
ICVK_STRUCT(LayoutCanary)

ICVK_END

// X(Name, index, is_push_constant) for every shared struct. index counts up from 0 in order: the
// layout probe binds struct `index` at binding index + 1 (tests/core/layout_test.cpp checks it).
#define ICVK_ALL_STRUCTS(X)        \
  X(UnitDispatchParams, 0, 1)      \
  X(DirectionSample, 1, 0)         \
  X(FrameSample, 2, 0)             \
  X(LayoutCanary, 3, 0)

#endif
