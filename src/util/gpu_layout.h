#pragma once
// C++ side of the std430 discipline for the structs in shaders/shared/types.h.
//
// At compile time (gpu_layout.cpp), every field's offsetof is checked against the offset std430
// gives it, and every struct's size against its std430 size, rounded to 16. At run time,
// struct_layouts() describes every field so the GPU layout probe can check where each landed.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "shared/types.h"

namespace icvk {

enum class ScalarKind : uint8_t { Float, Int, Uint };

struct FieldLayout {
  std::string_view name;
  size_t offset = 0;       // offsetof in the C++ struct
  uint32_t components = 0;  // 1..4 scalars of 4 bytes each
  ScalarKind kind = ScalarKind::Float;
};

struct StructLayout {
  std::string_view name;
  uint32_t index = 0;  // position in ICVK_ALL_STRUCTS
  size_t size = 0;
  bool push_constant = false;
  std::vector<FieldLayout> fields;
};

// Every struct of ICVK_ALL_STRUCTS, in order.
std::span<const StructLayout> struct_layouts();

// The sentinel the layout probe writes into component c of field f of struct s. Its float
// reading is a normal number in [0.5, 1), so no driver canonicalises or flushes it.
constexpr uint32_t probe_sentinel(uint32_t s, uint32_t f, uint32_t c) {
  return 0x3F000000u | ((s & 0x7Fu) << 16) | ((f & 0xFFu) << 8) | (c & 0xFFu);
}

namespace std430 {
// Alignment and size in bytes of a field type under std430 (GLSL 4.60 §7.6.2.2).
template <class T> struct Traits;
#define ICVK_STD430_TRAITS(T, align_, size_, comps_, kind_)                      \
  template <> struct Traits<T> {                                                 \
    static constexpr size_t align = align_, size = size_;                        \
    static constexpr uint32_t components = comps_;                               \
    static constexpr ScalarKind kind = ScalarKind::kind_;                        \
  };
ICVK_STD430_TRAITS(float, 4, 4, 1, Float)
ICVK_STD430_TRAITS(int32_t, 4, 4, 1, Int)
ICVK_STD430_TRAITS(uint32_t, 4, 4, 1, Uint)
ICVK_STD430_TRAITS(glm::vec2, 8, 8, 2, Float)
ICVK_STD430_TRAITS(glm::ivec2, 8, 8, 2, Int)
ICVK_STD430_TRAITS(glm::uvec2, 8, 8, 2, Uint)
ICVK_STD430_TRAITS(glm::vec3, 16, 12, 3, Float)
ICVK_STD430_TRAITS(glm::ivec3, 16, 12, 3, Int)
ICVK_STD430_TRAITS(glm::uvec3, 16, 12, 3, Uint)
ICVK_STD430_TRAITS(glm::vec4, 16, 16, 4, Float)
ICVK_STD430_TRAITS(glm::ivec4, 16, 16, 4, Int)
ICVK_STD430_TRAITS(glm::uvec4, 16, 16, 4, Uint)
#undef ICVK_STD430_TRAITS

constexpr size_t align_up(size_t x, size_t a) { return (x + a - 1) / a * a; }
}  // namespace std430
}  // namespace icvk
