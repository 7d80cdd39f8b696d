#version 460
// The layout probe: writes a distinct sentinel into every component of every field of every
// shared struct (struct `index` is bound at binding index + 1), and copies every field of the
// UnitDispatchParams push-constant block, component by component, to binding 0 (field f,
// component c at word 4f + c). The CPU checks each value landed at the field's offsetof.
// Sentinels follow probe_sentinel() in src/util/gpu_layout.h.
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
layout(push_constant) uniform Push { UnitDispatchParams pc; };
layout(std430, binding = 0) writeonly buffer PushCopy { uint push_words[]; };

#define ICVK_PROBE_BUFFER(Name, index, is_push) \
  layout(std430, binding = index + 1) writeonly buffer Probe##Name { Name items[]; } probe_##Name;
ICVK_ALL_STRUCTS(ICVK_PROBE_BUFFER)

void probe_set(out float v, uint s) { v = uintBitsToFloat(s); }
void probe_set(out int v, uint s) { v = int(s); }
void probe_set(out uint v, uint s) { v = s; }
void probe_set(out vec2 v, uint s) { v = uintBitsToFloat(uvec2(s, s + 1u)); }
void probe_set(out ivec2 v, uint s) { v = ivec2(uvec2(s, s + 1u)); }
void probe_set(out uvec2 v, uint s) { v = uvec2(s, s + 1u); }
void probe_set(out vec3 v, uint s) { v = uintBitsToFloat(uvec3(s, s + 1u, s + 2u)); }
void probe_set(out ivec3 v, uint s) { v = ivec3(uvec3(s, s + 1u, s + 2u)); }
void probe_set(out uvec3 v, uint s) { v = uvec3(s, s + 1u, s + 2u); }
void probe_set(out vec4 v, uint s) { v = uintBitsToFloat(uvec4(s, s + 1u, s + 2u, s + 3u)); }
void probe_set(out ivec4 v, uint s) { v = ivec4(uvec4(s, s + 1u, s + 2u, s + 3u)); }
void probe_set(out uvec4 v, uint s) { v = uvec4(s, s + 1u, s + 2u, s + 3u); }

void probe_put(uint k, float v) { push_words[k] = floatBitsToUint(v); }
void probe_put(uint k, int v) { push_words[k] = uint(v); }
void probe_put(uint k, uint v) { push_words[k] = v; }
void probe_put(uint k, vec2 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); }
void probe_put(uint k, ivec2 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); }
void probe_put(uint k, uvec2 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); }
void probe_put(uint k, vec3 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); probe_put(k + 2u, v.z); }
void probe_put(uint k, ivec3 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); probe_put(k + 2u, v.z); }
void probe_put(uint k, uvec3 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); probe_put(k + 2u, v.z); }
void probe_put(uint k, vec4 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); probe_put(k + 2u, v.z); probe_put(k + 3u, v.w); }
void probe_put(uint k, ivec4 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); probe_put(k + 2u, v.z); probe_put(k + 3u, v.w); }
void probe_put(uint k, uvec4 v) { probe_put(k, v.x); probe_put(k + 1u, v.y); probe_put(k + 2u, v.z); probe_put(k + 3u, v.w); }

#define ICVK_PROBE_FIELD(type, name) \
  probe_set(item.name, base | (f << 8u)); \
  f++;
#define ICVK_PROBE_STRUCT(Name, index, is_push) \
  {                                             \
    Name item;                                  \
    uint f = 0u;                                \
    uint base = 0x3F000000u | (uint(index) << 16u); \
    ICVK_FIELDS_##Name(ICVK_PROBE_FIELD)        \
    probe_##Name.items[0] = item;               \
  }
#define ICVK_COPY_PUSH_FIELD(type, name) \
  probe_put(4u * f, pc.name);            \
  f++;

void main() {
  if (gl_GlobalInvocationID.x != 0u) return;
  ICVK_ALL_STRUCTS(ICVK_PROBE_STRUCT)
  uint f = 0u;
  ICVK_FIELDS_UnitDispatchParams(ICVK_COPY_PUSH_FIELD)
}
