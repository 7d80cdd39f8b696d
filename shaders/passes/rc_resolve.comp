#version 460
// rc_resolve: the image of a glossy scene's cache render, per pixel
//   colour = direct (the direct pass's mean: emission seen, one-bounce light, and on glossy
//            surfaces the records do not serve, the BSDF's path-traced rest)
//          + L_o from the radiance records (rc_splat.comp) where they serve the pixel, the whole
//            BSDF's indirect light,
//          + else albedo / pi * E (the Lambertian part, cache_splat.comp), as cache_resolve.comp.
// A glossy scene has no --ic-cache-direct (host/ic/ic_render.cpp refuses it), so this kernel has
// no such branch.
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"
#include "shared/ic_common.h"
#include "shared/rc_layout.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(push_constant) uniform Push { IcPush pc; };
layout(std140, binding = ICVK_BINDING_FRAME) uniform Frame { FrameUniforms frame; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) readonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_ALBEDO) readonly buffer G3 { vec4 g_albedo[]; };
layout(std430, binding = ICVK_BINDING_IC_RESULT) readonly buffer Result { vec4 result[]; };
layout(std430, binding = ICVK_BINDING_IC_DIRECT) readonly buffer Direct { vec4 direct_sums[]; };
layout(std430, binding = ICVK_BINDING_IC_IMAGE) writeonly buffer Image { vec4 image[]; };
layout(std430, binding = ICVK_BINDING_RC_RESULT) readonly buffer RcResult { vec4 rc_result[]; };

#include "shared/bvh_layout.h"
#include "shared/prelude.h"

void main() {
  uint i = flat_invocation_index();
  if (i >= frame.width * frame.height) return;
  uint material = floatBitsToUint(g_normal[i].w);
  vec3 color = direct_sums[i].xyz * pc.direct_scale;
  if (material != k_no_hit) {
    vec4 rc = rc_result[i];
    color += rc_result_served(rc.w) ? rc.xyz : g_albedo[i].xyz * k_inv_pi * result[i].xyz;
  }
  image[i] = vec4(color, 1.0);
}
