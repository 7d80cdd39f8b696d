// cache_select.glsl: the site selection's body (passes/cache_select.comp; passes/rc_select.comp
// defines ICVK_RC_RECORDS first: radiance records also go where a served glossy lobe has no
// Lambertian part).
#include "shared/layout.h"
#include "shared/types.h"
#include "shared/ic_common.h"
#include "shared/bvh_layout.h"
#ifdef ICVK_RC_RECORDS
#include "shared/rc_layout.h"
#endif

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(constant_id = ICVK_SPEC_IC_STEP) const uint c_step = 0u;
layout(constant_id = ICVK_SPEC_IC_MEMO) const bool c_memo = false;
layout(push_constant) uniform Push { IcStepPush pc; };
layout(std140, binding = ICVK_BINDING_FRAME) uniform Frame { FrameUniforms frame; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) readonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_ALBEDO) readonly buffer G3 { vec4 g_albedo[]; };
layout(std430, binding = ICVK_BINDING_IC_RESULT) readonly buffer Result { vec4 result[]; };
layout(std430, binding = ICVK_BINDING_IC_SITES) writeonly buffer Sites { uvec4 sites[]; };
layout(std430, binding = ICVK_BINDING_IC_COUNTERS) buffer Counters { IcCounters counters; };
layout(std430, binding = ICVK_BINDING_IC_TAKEN) buffer Taken { uint taken[]; };
layout(std430, binding = ICVK_BINDING_IC_MEMO) buffer Memo { uint memo[]; };
layout(std430, binding = ICVK_BINDING_IC_SELECT) buffer Select { uint select_bits[]; };
layout(std430, binding = ICVK_BINDING_IC_GROUPS) buffer Groups { uvec4 groups[]; };
#ifdef ICVK_RC_RECORDS
layout(std430, binding = ICVK_BINDING_RC_MATERIALS) readonly buffer RcMaterials { RcBsdfTable rc_materials[]; };
#endif

shared uint s_bits[256];

uint grid_pixel(uint i) {
  uint gx = i % pc.grid_x;
  uint gy = i / pc.grid_x;
  return (pc.offset + gy * pc.spacing) * frame.width + pc.offset + gx * pc.spacing;
}

uint point_bits(uint i) {
  uint pixel = grid_pixel(i);
  if (taken[pixel] != 0u) return 0u;  // a pixel is a site once (its record would be the same)
  if (floatBitsToUint(g_normal[pixel].w) == k_no_hit) return 0u;
#ifdef ICVK_RC_RECORDS
  // A glossy lobe with no Lambertian part (a conductor) reflects the radiance records' light.
  uint material = floatBitsToUint(g_normal[pixel].w);
  if (reflects_nothing(g_albedo[pixel].xyz) && rc_materials[material].order == 0u) return 0u;
#else
  if (reflects_nothing(g_albedo[pixel].xyz)) return 0u;  // E is never used there
#endif
  uint bits = k_ic_select_candidate;
  if (result[pixel].w < pc.threshold) {
    bits |= k_ic_select_site;
    if (memo[pixel] == 0u) bits |= k_ic_select_trace;
  }
  return bits;
}

uvec4 counts_of(uint bits) {
  return uvec4((bits & k_ic_select_candidate) != 0u ? 1u : 0u, (bits & k_ic_select_site) != 0u ? 1u : 0u,
               (bits & k_ic_select_trace) != 0u ? 1u : 0u, 0u);
}

void main() {
  uint i = flat_invocation_index();
  uint lane = gl_LocalInvocationID.x;
  uint group = i / gl_WorkGroupSize.x;
  bool inside = i < pc.grid_count;
  if (c_step == 0u) {
    uint bits = inside ? point_bits(i) : 0u;
    if (inside) select_bits[i] = bits;
    s_bits[lane] = bits;
    barrier();
    if (lane == 0u && group < pc.groups) {
      uvec4 c = uvec4(0u);
      for (uint l = 0u; l < gl_WorkGroupSize.x; ++l) c += counts_of(s_bits[l]);
      groups[group] = c;
    }
    return;
  }
  uint bits = inside ? select_bits[i] : 0u;
  s_bits[lane] = bits;
  barrier();
  if ((bits & k_ic_select_site) == 0u) return;
  // This site's rank among the level's sites, and among those that trace.
  uvec4 before = uvec4(0u);
  for (uint l = 0u; l < lane; ++l) before += counts_of(s_bits[l]);
  uint rank = groups[group].y + before.y;
  if (rank >= counters.level_sites) return;  // past the cache's capacity
  uint record = counters.level_first + rank;
  uint pixel = grid_pixel(i);
  uint raw = record;
  uint how = k_ic_site_trace;
  if (c_memo) {
    if ((bits & k_ic_select_trace) != 0u) {
      raw = counters.level_raw_first + groups[group].z + before.z;
      if (raw >= pc.raw_capacity) {
        counters.raw_overflow = 1u;
        how = 0u;
      } else {
        memo[pixel] = raw + 1u;
      }
    } else {
      raw = memo[pixel] - 1u;
      how = 0u;
    }
  }
  sites[record] = uvec4(pixel, raw, 0u, how);
  taken[pixel] = 1u;
}
