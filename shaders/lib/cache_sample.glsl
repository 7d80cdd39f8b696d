// cache_sample.glsl: the record kernel's body (passes/cache_sample.comp, the irradiance record;
// passes/rc_sample.comp defines ICVK_RC_RECORDS first and gets the radiance record: the same
// irradiance record and, from the same strata, its hemispherical-harmonic coefficients).
// The gather paths take their first vertex's light sample from the record's stratified set
// (shared/ic_gather.h); no other kernel carries the field.
#define ICVK_LIGHT_STRATA 1
#include "lib/scene_shading.glsl"
#include "shared/ic_common.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/ic_switches.glsl"
layout(constant_id = ICVK_SPEC_IC_HESSIAN) const uint c_hessian = 0u;
layout(constant_id = ICVK_SPEC_IC_MEMO) const bool c_memo = false;
layout(constant_id = ICVK_SPEC_IC_REFINE) const bool c_refine = false;
layout(push_constant) uniform Push { IcPush push_constants; };
// The push constants with this kernel's switches folded (lib/ic_switches.glsl).
IcPush pc = ic_switched(push_constants, k_ic_record_switches);
layout(std430, binding = ICVK_BINDING_GBUFFER_POSITION) readonly buffer G0 { vec4 g_position[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_NORMAL) readonly buffer G1 { vec4 g_normal[]; };
layout(std430, binding = ICVK_BINDING_GBUFFER_GEOMETRY) readonly buffer G2 { vec4 g_geometry[]; };
layout(std430, binding = ICVK_BINDING_IC_SITES) buffer Sites { uvec4 sites[]; };
layout(std430, binding = ICVK_BINDING_IC_RECORDS) writeonly buffer Records { IcRecord records[]; };
layout(std430, binding = ICVK_BINDING_IC_RAW) writeonly buffer Raw { IcRecord raw[]; };
layout(std430, binding = ICVK_BINDING_IC_COUNTERS) buffer Counters { IcCounters counters; };
#ifdef ICVK_RC_RECORDS
// The record's coefficients beside it: rc_coefficient_floats per coefficient, order^2 of them.
layout(constant_id = ICVK_SPEC_RC_ORDER) const uint c_rc_order = 1u;
layout(std430, binding = ICVK_BINDING_RC_COEFFICIENTS) writeonly buffer Coefficients { float rc_coefficients[]; };
#endif

shared bool s_skip;

shared vec4 s_strata[k_ic_max_strata];

// With refinement: each stratum's super-sample count (a byte each, shared/ic_refine.h).
shared uint s_extra[(k_ic_max_strata + 3u) / 4u];

// Per lane: luminance sum and sample count of its strata (the relative Hessian's mean); with
// refinement first its strata's pilot sums (ic_stratum_pilot).
shared vec2 s_luminance[k_ic_record_lanes];

vec4 ic_stratum(uint j, uint k) { return s_strata[j * pc.strata_n + k]; }
void ic_set_stratum(uint j, uint k, vec4 v) { s_strata[j * pc.strata_n + k] = v; }

#include "shared/ic_gradients.h"
#include "shared/ic_gather.h"

// The record's site and the gather's seed, for ic_stratum_dir (the mesh recomputes each sample's
// direction rather than keep a second array in shared memory).
uint g_site;
uint g_seed;
vec3 ic_stratum_dir(uint j, uint k) { return ic_sample_dir(g_site, j, k, pc.strata_m, pc.strata_n, 0u, g_seed); }

// The record's point and gather frame, for ic_refine_sample.
FrameUniforms g_frame;
vec3 g_record_position;
vec3 g_ng;
vec3 g_t;
vec3 g_b;
vec3 g_ns;
IcGatherSample ic_refine_sample(uint j, uint k, uint c) {
  return ic_gather_sample(g_frame, c_features, pc.flags, g_site, j, k, pc.strata_m, pc.strata_n, c, g_record_position, g_ng, g_t,
                          g_b, g_ns);
}

#include "shared/ic_hessian_record.h"
#include "shared/ic_refine.h"
#ifdef ICVK_RC_RECORDS
#include "shared/rc_record.h"

// Coefficient c (hsh_index order) of the record, from the strata in shared memory.
void store_coefficient(uint record, uint c, uint m, uint n) {
  RcCoefficient k = rc_coefficient_at(c, m, n);
  uint b = (record * c_rc_order * c_rc_order + c) * k_rc_coefficient_floats;
  for (uint p = 0u; p < 5u; ++p) {
    vec3 v = rc_coefficient_part(k, p);
    rc_coefficients[b + 3u * p] = v.x;
    rc_coefficients[b + 3u * p + 1u] = v.y;
    rc_coefficients[b + 3u * p + 2u] = v.z;
  }
}
#endif

// The lanes' sums reuse the strata's shared memory (src/ic/cpu_cache.cpp checks that they fit).
const uint k_sum_vec4s = 11u;
const uint k_mesh_vec4s = 7u;

void store_sums(uint lane, IcSums s) {
  uint b = lane * k_sum_vec4s;
  s_strata[b] = vec4(s.irradiance, s.inv_distance);
  s_strata[b + 1u] = vec4(s.rot_r, s.min_distance);
  s_strata[b + 2u] = vec4(s.rot_g, uintBitsToFloat(s.rays));
  s_strata[b + 3u] = vec4(s.rot_b, uintBitsToFloat(s.samples));
  s_strata[b + 4u] = vec4(s.trans_r, s.noise.x);
  s_strata[b + 5u] = vec4(s.trans_g, s.noise.y);
  s_strata[b + 6u] = vec4(s.trans_b, uintBitsToFloat(s.extra | (s.supersampled << 20u)));
  s_strata[b + 7u] = s.horizon.lo;
  s_strata[b + 8u] = s.horizon.hi;
  s_strata[b + 9u] = s.horizon.up_lo;
  s_strata[b + 10u] = s.horizon.up_hi;
}

// The mesh sums go after all lanes' IcSums.
const uint k_mesh_base = k_sum_vec4s * k_ic_record_lanes;

void store_mesh_sums(uint lane, IcMeshSums s) {
  uint b = k_mesh_base + lane * k_mesh_vec4s;
  s_strata[b] = s.e;
  s_strata[b + 1u] = vec4(s.grad_r, s.hess_unit.x);
  s_strata[b + 2u] = vec4(s.grad_g, s.hess_unit.y);
  s_strata[b + 3u] = vec4(s.grad_b, s.hess_unit.z);
  s_strata[b + 4u] = vec4(s.hess_r, s.grad_unit.x);
  s_strata[b + 5u] = vec4(s.hess_g, s.grad_unit.y);
  s_strata[b + 6u] = vec4(s.hess_b, s.grad_unit.z);
}

IcMeshSums load_mesh_sums(uint lane) {
  uint b = k_mesh_base + lane * k_mesh_vec4s;
  IcMeshSums s;
  s.e = s_strata[b];
  s.grad_r = s_strata[b + 1u].xyz;
  s.grad_g = s_strata[b + 2u].xyz;
  s.grad_b = s_strata[b + 3u].xyz;
  s.hess_r = s_strata[b + 4u].xyz;
  s.hess_g = s_strata[b + 5u].xyz;
  s.hess_b = s_strata[b + 6u].xyz;
  s.hess_unit = vec3(s_strata[b + 1u].w, s_strata[b + 2u].w, s_strata[b + 3u].w);
  s.grad_unit = vec3(s_strata[b + 4u].w, s_strata[b + 5u].w, s_strata[b + 6u].w);
  return s;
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
  s.noise = vec2(s_strata[b + 4u].w, s_strata[b + 5u].w);
  s.trans_b = s_strata[b + 6u].xyz;
  uint refined = floatBitsToUint(s_strata[b + 6u].w);  // k_ic_refine_max_samples M N < 2^20
  s.extra = refined & 0xfffffu;
  s.supersampled = refined >> 20u;
  s.horizon.lo = s_strata[b + 7u];
  s.horizon.hi = s_strata[b + 8u];
  s.horizon.up_lo = s_strata[b + 9u];
  s.horizon.up_hi = s_strata[b + 10u];
  return s;
}

void main() {
  uint group = pc.dispatch_first + gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
  if (group >= counters.level_sites) return;  // the same for the whole workgroup: no barrier is skipped by part of it
  uint lane = gl_LocalInvocationID.x;
  uint lanes = gl_WorkGroupSize.x;
  uint record = counters.level_first + group;
  uvec4 site4 = sites[record];
  // One lane reads the host's cancel flag, so that the whole workgroup agrees.
  if (lane == 0u) s_skip = counters.cancel != 0u;
  barrier();
  if (s_skip) return;
  if ((site4.w & k_ic_site_trace) == 0u) {
    // The memo holds this site's raw record (cache_shape reads it): nothing to trace.
    if (lane == 0u) {
      sites[record] = uvec4(site4.x, site4.y, 0u, site4.w | k_ic_site_made);
      atomicAdd(counters.done, 1u);
    }
    return;
  }
  uint site = site4.x;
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
  g_site = site;
  g_seed = g.seed;
  if (c_refine) {
    g_frame = g;
    g_record_position = position;
    g_ng = ng;
    g_t = t;
    g_b = b;
    g_ns = ns;
  }

  IcSums sums = ic_empty_sums();
  vec2 luminance = vec2(0.0);
  for (uint s = lane; s < m * n; s += lanes) {
    uint j = s / n;
    uint k = s - j * n;
    IcGatherSample gs = ic_gather(g, c_features, pc.flags, site, j, k, m, n, position, ng, t, b, ns);
    s_strata[s] = vec4(gs.radiance, gs.distance);
    sums.rays += gs.rays;
    if (!c_refine) {
      ic_add_sample(sums, gs.local_dir, gs.radiance, gs.distance, ic_rotation_min_cos(m));
      if (gs.distance != k_ic_no_sample) luminance += vec2(ic_luminance(gs.radiance), 1.0);
    }
  }
  if (c_refine) {
    // Super-samples where the pilots say they lower the error most (shared/ic_refine.h): every
    // count is decided from the pilots before any stratum changes, then the sums over the
    // strata's final values.
    barrier();
    vec2 pilot = vec2(0.0);
    for (uint s = lane; s < m * n; s += lanes) {
      uint j = s / n;
      pilot += ic_stratum_pilot(j, s - j * n, m, n);
    }
    s_luminance[lane] = pilot;
    for (uint w = lane; w < (m * n + 3u) / 4u; w += lanes) s_extra[w] = 0u;
    barrier();
    vec2 total_pilot = vec2(0.0);
    for (uint l = 0u; l < lanes; ++l) total_pilot += s_luminance[l];
    float lambda = ic_refine_lambda(total_pilot, pc.record_error, pc.record_budget, m * n);
    uint demand = 0u;
    uint sampled = 0u;
    for (uint s = lane; s < m * n; s += lanes) {
      uint j = s / n;
      vec2 p = ic_stratum_pilot(j, s - j * n, m, n);
      if (s_strata[s].w != k_ic_no_sample) sampled += 1u;
      demand += ic_refine_extra(p.x, lambda);
    }
    lambda = ic_lane_lambda(lambda, demand, sampled, pc.record_budget);
    for (uint s = lane; s < m * n; s += lanes) {
      uint j = s / n;
      uint extra = ic_refine_extra(ic_stratum_pilot(j, s - j * n, m, n).x, lambda);
      if (extra == 0u) {
        vec3 p = ic_pilot_noise(j, s - j * n, n);
        sums.noise += vec2(p.x, p.y);
      } else {
        atomicOr(s_extra[s >> 2u], extra << (8u * (s & 3u)));
      }
    }
    barrier();
    for (uint s = lane; s < m * n; s += lanes) {
      uint extra = (s_extra[s >> 2u] >> (8u * (s & 3u))) & 0xffu;
      uint j = s / n;
      if (extra != 0u) ic_refine_stratum(sums, j, s - j * n, extra);
    }
    barrier();
    for (uint s = lane; s < m * n; s += lanes) {
      uint j = s / n;
      vec4 c = s_strata[s];
      ic_add_sample(sums, ic_stratum_dir(j, s - j * n), c.xyz, c.w, ic_rotation_min_cos(m));
      if (c.w != k_ic_no_sample) luminance += vec2(ic_luminance(c.xyz), 1.0);
    }
  }
  if (c_hessian != k_ic_hessian_none) s_luminance[lane] = luminance;
  barrier();
  for (uint s = lane; s < m * n; s += lanes) {
    uint j = s / n;
    ic_add_walls(sums, j, s - j * n, m, n);
    if (!c_refine) ic_add_noise(sums, j, s - j * n, n);
  }
  IcMeshSums mesh = ic_mesh_empty();
  uint mode = k_ic_hessian_none;
  float mean_y = 0.0;
  if (c_hessian != k_ic_hessian_none) {
    // Every lane sums the lanes' luminance in the same order, so all agree on the mode: a black
    // hemisphere falls back to the geometric Hessian.
    vec2 total_y = vec2(0.0);
    for (uint l = 0u; l < lanes; ++l) total_y += s_luminance[l];
    mean_y = total_y.y > 0.0 ? total_y.x / total_y.y : 0.0;
    mode = ic_mesh_mode(c_hessian, mean_y);
    uint pole = ic_mesh_pole_sector(n);
    for (uint s = lane; s < m * n; s += lanes) {
      uint j = s / n;
      ic_mesh_add_stratum(mesh, mode, j, s - j * n, m, n, pole, pc.far_distance);
    }
  }
#ifdef ICVK_RC_RECORDS
  // The radiance record's coefficients, a lane each, while the strata are still in shared memory.
  // Each coefficient's sum over the strata is about 1,100 loop iterations of lavapipe's 65535 per
  // invocation (docs/architecture.md; the basis functions' own loops are unrolled, shared/hsh.h):
  // two rounds at order 10 fit beside the gather.
  uint count = c_rc_order * c_rc_order;
  for (uint round = 0u; round < (count + lanes - 1u) / lanes; ++round) {
    uint c = round * lanes + lane;
    if (c < count) store_coefficient(record, c, m, n);
  }
#endif
  barrier();
  store_sums(lane, sums);
  if (c_hessian != k_ic_hessian_none) store_mesh_sums(lane, mesh);
  barrier();
  if (lane != 0u) return;
  IcSums total = load_sums(0u);
  for (uint l = 1u; l < lanes; ++l) ic_merge_sums(total, load_sums(l));
  float pixel_width = ic_pixel_width(gg.w, normalize(position - frame.cam_position), ng);
  IcMeshSums mesh_total = ic_mesh_empty();
  if (c_hessian != k_ic_hessian_none) {
    mesh_total = load_mesh_sums(0u);
    for (uint l = 1u; l < lanes; ++l) ic_mesh_merge(mesh_total, load_mesh_sums(l));
  }
  IcRecord r = ic_record_from_sums(total, mesh_total, mode, mean_y, m, n, position, ns, t, b, pixel_width, site, pc);
  if (c_memo) {
    raw[site4.y] = r;
  } else {
    records[record] = r;
  }
  sites[record] = uvec4(site, site4.y, total.rays, site4.w | k_ic_site_made);
  atomicAdd(counters.done, 1u);
}
