// prelude.h: lets one header compile as GLSL (glslc) and as C++20 (g++).
//
// Shared code is written in the common subset: GLSL spellings (vec3, uint, dot, floor, ...),
// which GLM provides in C++; no swizzles, references, templates, recursion or `auto`;
// float literals always carry the `f` suffix so C++ never widens to double.
//   INLINE     function qualifier (C++ `inline`, nothing in GLSL)
//   OUT(T)     output parameter (C++ `T&`, GLSL `out T`)
//   INOUT(T)   in/out parameter (C++ `T&`, GLSL `inout T`)
//   IN_ARRAY(T, name, N) / OUT_ARRAY / INOUT_ARRAY  an array parameter `T name[N]` (C++ passes
//     a reference to the array, GLSL copies it in or out)
//   PRECISE    GLSL `precise` (no fused multiply-add); nothing in C++, built with -ffp-contract=off
//   ICVK_BEGIN / ICVK_END  open and close namespace icvk::gpu in C++, nothing in GLSL
//     (it also pulls in GLM's names, so `using namespace icvk::gpu` brings glm along).
// OUT and INOUT differ in one way: GLSL copies out on return, C++ references alias. So never read
// an OUT parameter before writing it, and never pass one variable to two OUT/INOUT parameters.
#ifndef ICVK_SHARED_PRELUDE_H
#define ICVK_SHARED_PRELUDE_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#define INLINE inline
#define OUT(T) T&
#define INOUT(T) T&
#define PRECISE
#define IN_ARRAY(T, name, N) const T (&name)[N]
#define OUT_ARRAY(T, name, N) T (&name)[N]
#define INOUT_ARRAY(T, name, N) T (&name)[N]
#define ICVK_BEGIN namespace icvk::gpu { using namespace glm;
#define ICVK_END }
#else
#define INLINE
#define OUT(T) out T
#define INOUT(T) inout T
#define PRECISE precise
#define IN_ARRAY(T, name, N) T name[N]
#define OUT_ARRAY(T, name, N) out T name[N]
#define INOUT_ARRAY(T, name, N) inout T name[N]
#define ICVK_BEGIN
#define ICVK_END
#endif

// Structs shared with buffers are declared from a field list, so that the C++ size checks and the
// GPU layout probe (tests/gpu/layout_probe_test.cpp) walk exactly the fields the struct has:
//   #define ICVK_FIELDS_Name(F) F(vec4, a) F(uint, b) ...
//   ICVK_STRUCT(Name)
// Field types: float, int, uint and their 2-, 3- and 4-component vectors. Arrays and nested
// structs are not supported (the std430 checks would not see them): flatten them into vec4s.
#define ICVK_DECLARE_FIELD(type, name) type name;
#define ICVK_STRUCT(Name) struct Name { ICVK_FIELDS_##Name(ICVK_DECLARE_FIELD) };

ICVK_BEGIN
const float k_pi = 3.14159265358979323846f;
const float k_inv_pi = 0.31830988618379067154f;
const float k_two_pi = 6.28318530717958647692f;
ICVK_END

#endif
