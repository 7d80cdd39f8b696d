#version 460
// cache_resolve: the image of an irradiance-cache render, per pixel
//   colour = direct (the direct pass's mean: emission seen + one-bounce light, or the sky)
//          + albedo / pi * E_indirect (the cache, cache_splat.comp)
// With k_ic_cache_direct the records hold total irradiance and no direct pass ran: the pixel gets
// the emission it sees (front faces) or the sky instead of the direct pass's mean, and that light
// goes back into the direct buffer: it is the image's `direct` layer (host/ic/ic_render.cpp).
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"
#include "shared/ic_common.h"
#include "shared/features.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
#include "lib/ic_switches.glsl"
layout(constant_id = ICVK_SPEC_HAS_SKY) const bool c_has_sky = false;
layout(push_constant) uniform Push { IcPush pc; };
layout(std140, binding = ICVK_BINDING_FRAME) uniform Frame { FrameUniforms frame; };
layout(std430, binding = ICVK_BINDING_MATERIALS) readonly buffer Materials { GpuMaterial materials[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) readonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_ALBEDO) readonly buffer G3 { vec4 g_albedo[]; };
layout(std430, binding = ICVK_BINDING_IC_RESULT) readonly buffer Result { vec4 result[]; };
layout(std430, binding = ICVK_BINDING_IC_DIRECT) buffer Direct { vec4 direct_sums[]; };
layout(std430, binding = ICVK_BINDING_IC_IMAGE) writeonly buffer Image { vec4 image[]; };

#include "shared/bvh_layout.h"
#include "shared/prelude.h"

void main() {
  uint i = flat_invocation_index();
  if (i >= frame.width * frame.height) return;
  uint material = floatBitsToUint(g_normal[i].w);
  IcPush p = ic_switched(pc, k_ic_resolve_switches);
  vec3 color;
  if ((p.flags & k_ic_cache_direct) == 0u) {
    color = direct_sums[i].xyz * pc.direct_scale;
  } else {
    if (material == k_no_hit) {
      color = c_has_sky ? frame.sky_radiance : vec3(0.0);
    } else {
      color = g_albedo[i].w > 0.0 ? materials[material].emission : vec3(0.0);
    }
    direct_sums[i] = vec4(color, 0.0);
  }
  if (material != k_no_hit) color += g_albedo[i].xyz * k_inv_pi * result[i].xyz;
  image[i] = vec4(color, 1.0);
}
