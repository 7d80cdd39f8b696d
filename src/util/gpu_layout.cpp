#include "util/gpu_layout.h"

#include <array>

namespace icvk {
namespace {
using namespace icvk::gpu;

// Returns true when every field of S sits at its std430 offset and S has its std430 size.
// Built from the same field list as the struct, so no field can be left out.
#define ICVK_CHECK_FIELD(type, name)                                   \
  offset = std430::align_up(offset, std430::Traits<type>::align);       \
  if (offsetof(S, name) != offset) return false;                        \
  offset += std430::Traits<type>::size;                                 \
  if (std430::Traits<type>::align > max_align) max_align = std430::Traits<type>::align;

#define ICVK_STD430_MATCHES(Name, index_, is_push)                                           \
  constexpr bool std430_matches_##Name() {                                            \
    using S = Name;                                                                   \
    size_t offset = 0, max_align = 4;                                                 \
    ICVK_FIELDS_##Name(ICVK_CHECK_FIELD)                                              \
    return sizeof(S) == std430::align_up(offset, max_align) && sizeof(S) % 16 == 0;   \
  }                                                                                   \
  static_assert(std430_matches_##Name(), #Name ": C++ layout differs from std430");
ICVK_ALL_STRUCTS(ICVK_STD430_MATCHES)
#undef ICVK_STD430_MATCHES
#undef ICVK_CHECK_FIELD

// Key sizes and offsets, spelled out so that a reader sees them (the generic check above is
// what guarantees them all).
static_assert(sizeof(UnitDispatchParams) == 32 && offsetof(UnitDispatchParams, fparams) == 16);
static_assert(sizeof(DirectionSample) == 16);
static_assert(sizeof(FrameSample) == 48 && offsetof(FrameSample, normal) == 32);
static_assert(sizeof(LayoutCanary) == 64 && offsetof(LayoutCanary, after_v3) == 12 &&
              offsetof(LayoutCanary, v2) == 16 && offsetof(LayoutCanary, iv4) == 32 &&
              offsetof(LayoutCanary, uv2) == 48);

#define ICVK_FIELD_ENTRY(type, name)                                                     \
  fields.push_back({#name, offsetof(S, name), std430::Traits<type>::components, std430::Traits<type>::kind});

#define ICVK_LAYOUT_ENTRY(Name, index_, is_push)                                      \
  {                                                                          \
    using S = Name;                                                          \
    std::vector<FieldLayout> fields;                                         \
    ICVK_FIELDS_##Name(ICVK_FIELD_ENTRY)                                     \
    layouts.push_back({#Name, index_, sizeof(S), is_push != 0, std::move(fields)}); \
  }

std::vector<StructLayout> build_layouts() {
  std::vector<StructLayout> layouts;
  ICVK_ALL_STRUCTS(ICVK_LAYOUT_ENTRY)
  return layouts;
}
#undef ICVK_LAYOUT_ENTRY
#undef ICVK_FIELD_ENTRY
}  // namespace

std::span<const StructLayout> struct_layouts() {
  static const std::vector<StructLayout> layouts = build_layouts();
  return layouts;
}
}  // namespace icvk
