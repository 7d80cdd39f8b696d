#version 460
// cache_shape: Hessian records get their radii (shared/ic_hessian_record.h): the record kernel
// writes them raw, with the Hessian's eigenvalues, and this step sizes them for the threshold in
// the push constants. With the memo (the record-budget search, ICVK_SPEC_IC_MEMO) the raw records
// stay in their own store, so a later try with another threshold re-shapes them without tracing.
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"
#include "shared/ic_common.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
#include "lib/ic_switches.glsl"
layout(constant_id = ICVK_SPEC_IC_MEMO) const bool c_memo = false;
layout(push_constant) uniform Push { IcPush pc; };
layout(std430, binding = ICVK_BINDING_IC_SITES) readonly buffer Sites { uvec4 sites[]; };
layout(std430, binding = ICVK_BINDING_IC_RECORDS) buffer Records { IcRecord records[]; };
layout(std430, binding = ICVK_BINDING_IC_RAW) readonly buffer Raw { IcRecord raw[]; };
layout(std430, binding = ICVK_BINDING_IC_COUNTERS) readonly buffer Counters { IcCounters counters; };

// The record's sums are done: shaping reads no strata (the shared headers' includer hooks).
vec4 ic_stratum(uint j, uint k) { return vec4(0.0); }
vec3 ic_stratum_dir(uint j, uint k) { return vec3(0.0, 0.0, 1.0); }

#include "shared/ray.h"
#include "shared/ic_gradients.h"
#include "shared/ic_hessian_record.h"

void main() {
  uint k = flat_invocation_index();
  if (k >= counters.level_sites) return;
  uint i = counters.level_first + k;
  uvec4 site = sites[i];
  if ((site.w & k_ic_site_made) == 0u) return;  // cancelled: the host drops it
  IcRecord r;
  if (c_memo) {
    r = raw[site.y];
  } else {
    r = records[i];
  }
  // Traced in an earlier try, perhaps at another level: it belongs to this one now.
  r.level_flags = (r.level_flags & ~k_ic_level_mask) | (pc.level & k_ic_level_mask);
  records[i] = ic_shape_hessian_record(r, ic_switched(pc, k_ic_shape_switches));
}
