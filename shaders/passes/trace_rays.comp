#version 460
// trace_rays: one ray per invocation from a buffer, closest hit (or, with spec constant
// ICVK_SPEC_TRACE_ANY_HIT, occlusion: prim = 0 if anything is hit, else k_no_hit). Used by the
// traversal tests and `icvk bench traversal`.
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"
#include "lib/scene_bvh.glsl"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(constant_id = ICVK_SPEC_TRACE_ANY_HIT) const bool c_any_hit = false;
layout(push_constant) uniform Push { uint ray_count; } pc;
layout(std430, binding = ICVK_BINDING_TRACE_RAYS) readonly buffer Rays { RayDesc rays[]; };
layout(std430, binding = ICVK_BINDING_TRACE_HITS) writeonly buffer Hits { RayHit hits[]; };

void main() {
  uint i = flat_invocation_index();
  if (i >= pc.ray_count) return;
  RayDesc d = rays[i];
  PreparedRay r = prepare_ray(d.origin, d.dir, d.tmin);
  RayHit h;
  if (c_any_hit) {
    h.t = d.tmax;
    h.prim = trace_any(r, d.tmax) ? 0u : k_no_hit;
    h.b1 = 0.0;
    h.b2 = 0.0;
  } else {
    trace_closest(r, d.tmax, h);
  }
  hits[i] = h;
}
