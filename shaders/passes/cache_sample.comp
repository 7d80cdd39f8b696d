#version 460
// cache_sample: computes irradiance-cache records, one workgroup per record. Each lane traces
// every 64th stratum of the M x N hemisphere from the record's G-buffer point (shared/ic_gather.h)
// and keeps it in shared memory; then each lane adds the wall terms of its strata (the
// translational gradient needs the neighbours' radiance and distance), and lane 0 sums the
// lanes in order and finishes the record (shared/ic_gradients.h).
#extension GL_GOOGLE_include_directive : require
#include "lib/scene_shading.glsl"
#include "shared/ic_common.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
layout(push_constant) uniform Push { IcPush pc; };
layout(std430, binding = ICVK_BINDING_GBUFFER_POSITION) readonly buffer G0 { vec4 g_position[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) readonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_GEOMETRY) readonly buffer G2 { vec4 g_geometry[]; };
layout(std430, binding = ICVK_BINDING_IC_SITES) buffer Sites { uvec2 sites[]; };
layout(std430, binding = ICVK_BINDING_IC_RECORDS) writeonly buffer Records { IcRecord records[]; };

shared vec4 s_strata[k_ic_max_strata];

vec4 ic_stratum(uint j, uint k) { return s_strata[j * pc.strata_n + k]; }

#include "shared/ic_gradients.h"
#include "shared/ic_gather.h"

// The lanes' sums reuse the strata's shared memory (src/ic/cpu_cache.cpp checks that they fit).
const uint k_sum_vec4s = 7u;

void store_sums(uint lane, IcSums s) {
  uint b = lane * k_sum_vec4s;
  s_strata[b] = vec4(s.irradiance, s.inv_distance);
  s_strata[b + 1u] = vec4(s.rot_r, s.min_distance);
  s_strata[b + 2u] = vec4(s.rot_g, uintBitsToFloat(s.rays));
  s_strata[b + 3u] = vec4(s.rot_b, uintBitsToFloat(s.samples));
  s_strata[b + 4u] = vec4(s.trans_r, 0.0);
  s_strata[b + 5u] = vec4(s.trans_g, 0.0);
  s_strata[b + 6u] = vec4(s.trans_b, 0.0);
}

IcSums load_sums(uint lane) {
  uint b = lane * k_sum_vec4s;
  IcSums s;
  s.irradiance = s_strata[b].xyz;
  s.inv_distance = s_strata[b].w;
  s.rot_r = s_strata[b + 1u].xyz;
  s.min_distance = s_strata[b + 1u].w;
  s.rot_g = s_strata[b + 2u].xyz;
  s.rays = floatBitsToUint(s_strata[b + 2u].w);
  s.rot_b = s_strata[b + 3u].xyz;
  s.samples = floatBitsToUint(s_strata[b + 3u].w);
  s.trans_r = s_strata[b + 4u].xyz;
  s.trans_g = s_strata[b + 5u].xyz;
  s.trans_b = s_strata[b + 6u].xyz;
  return s;
}

void main() {
  uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (group >= pc.count) return;  // the same for the whole workgroup: no barrier is skipped by part of it
  uint lane = gl_LocalInvocationID.x;
  uint lanes = gl_WorkGroupSize.x;
  uint record = pc.first + group;
  uint site = sites[record].x;
  vec4 gp = g_position[site];
  vec4 gn = g_normal[site];
  vec4 gg = g_geometry[site];
  vec3 position = gp.xyz;
  vec3 ns = gn.xyz;
  vec3 ng = gg.xyz;
  vec3 t;
  vec3 b;
  frame_from_normal(ns, t, b);
  FrameUniforms g = ic_gather_frame(frame, pc.bounces);
  uint m = pc.strata_m;
  uint n = pc.strata_n;

  IcSums sums = ic_empty_sums();
  for (uint s = lane; s < m * n; s += lanes) {
    uint j = s / n;
    uint k = s - j * n;
    IcGatherSample gs = ic_gather(g, c_features, pc.flags, site, j, k, m, n, position, ng, t, b, ns);
    s_strata[s] = vec4(gs.radiance, gs.distance);
    ic_add_sample(sums, gs.local_dir, gs.radiance, gs.distance, ic_rotation_min_cos(m));
    sums.rays += gs.rays;
  }
  barrier();
  for (uint s = lane; s < m * n; s += lanes) {
    uint j = s / n;
    ic_add_walls(sums, j, s - j * n, m, n);
  }
  barrier();
  store_sums(lane, sums);
  barrier();
  if (lane != 0u) return;
  IcSums total = load_sums(0u);
  for (uint l = 1u; l < lanes; ++l) ic_merge_sums(total, load_sums(l));
  float pixel_width = ic_pixel_width(gg.w, normalize(position - frame.cam_position), ng);
  records[record] = ic_finish_record(total, m, n, position, ns, t, b, pixel_width, site, pc);
  sites[record].y = total.rays;
}
