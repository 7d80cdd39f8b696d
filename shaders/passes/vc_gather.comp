#version 460
// vc_gather: the volumetric radiance cache's record gather (shared/volume_cache.h). Invocation i
// takes chunk i % chunks of new record i / chunks: chunk_samples light and direction samples at
// its site, summed (k_vc_sum_floats floats); the host adds the chunks and finishes the record
// (src/render/volume_records.h). Only a scene with media under --method ic creates it.
#extension GL_GOOGLE_include_directive : require
#define ICVK_MEDIA 1
#include "shared/layout.h"
#include "shared/types.h"

layout(std430, binding = ICVK_BINDING_MEDIA) readonly buffer Media { GpuMedium media[]; };
layout(std430, binding = ICVK_BINDING_MEDIA_DATA) readonly buffer MediaData { float media_data[]; };
GpuMedium scene_medium(uint i) { return media[i]; }
uint scene_medium_count() { return uint(media.length()); }
float scene_media_data(uint i) { return media_data[i]; }

#include "lib/scene_shading.glsl"
#include "shared/volume_cache.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(push_constant) uniform Push { VcPush pc; };
layout(std430, binding = ICVK_BINDING_VC_SITES) readonly buffer Sites { vec4 sites[]; };
layout(std430, binding = ICVK_BINDING_VC_SUMS) writeonly buffer Sums { float sums[]; };

void main() {
  uint i = flat_invocation_index();
  uint site = i / pc.chunks;
  if (site >= pc.site_count) return;
  uint chunk = i % pc.chunks;
  vec3 x = sites[site].xyz;
  VcSums s = vc_gather(frame, c_features, x, pc.fd_step, pc.stream_base + site, chunk * pc.chunk_samples,
                       pc.chunk_samples, pc.nz, pc.nphi, (pc.flags & k_vc_single_in_records) != 0u);
  uint base = i * k_vc_sum_floats;
  // The layout of vc_sum_float, with constant indices (a dynamic index into s would put the whole
  // struct in scratch memory for the gather).
  for (uint k = 0u; k < 9u; ++k)
    for (uint c = 0u; c < 3u; ++c) {
      sums[base + k_vc_sum_c + 3u * k + c] = s.c[k][c];
      sums[base + k_vc_sum_interior + 3u * k + c] = s.interior[k][c];
      sums[base + k_vc_sum_flux + 3u * k + c] = s.flux[k][c];
    }
  for (uint k = 0u; k < 27u; ++k)
    for (uint c = 0u; c < 3u; ++c) {
      sums[base + k_vc_sum_grad + 3u * k + c] = s.grad[k][c];
      sums[base + k_vc_sum_lbar + 3u * k + c] = s.lbar[k][c];
    }
  for (uint k = 0u; k < 3u; ++k)
    for (uint c = 0u; c < 3u; ++c) sums[base + k_vc_sum_band1 + 3u * k + c] = s.band1[k][c];
  sums[base + k_vc_sum_rays] = s.rays;
}
