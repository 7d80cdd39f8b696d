#version 460
// cache_scan: one workgroup turns per-block counts into exclusive offsets, in index order (so the
// result never depends on timing), and writes the totals into the build's counters.
//   step 0 (sites): groups[] (cache_select's per-workgroup candidates, sites, traced) become each
//                   workgroup's first rank; the counters get the level's counts, the capacity cut,
//                   the memo's new slots and the record kernel's indirect dispatch.
//   step 1 (tiles): tile_cursor[] (cache_bin's entry count per tile) becomes the CSR offsets
//                   tile_ranges[0 .. tiles] and the fill cursors; the counters get the entry count.
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
layout(constant_id = ICVK_SPEC_IC_STEP) const uint c_step = 0u;
layout(push_constant) uniform Push { IcStepPush pc; };
layout(std430, binding = ICVK_BINDING_IC_COUNTERS) buffer Counters { IcCounters counters; };
layout(std430, binding = ICVK_BINDING_IC_GROUPS) buffer Groups { uvec4 groups[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_RANGES) buffer Ranges { uint tile_ranges[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_CURSOR) buffer Cursor { uint tile_cursor[]; };

shared uvec4 s_sums[256];

uvec4 load(uint k) { return c_step == 0u ? groups[k] : uvec4(tile_cursor[k], 0u, 0u, 0u); }

void store(uint k, uvec4 offset) {
  if (c_step == 0u) {
    groups[k] = offset;
  } else {
    tile_ranges[k] = offset.x;
    tile_cursor[k] = offset.x;
  }
}

void main() {
  uint lane = gl_LocalInvocationID.x;
  uint lanes = gl_WorkGroupSize.x;
  uint n = c_step == 0u ? pc.groups : pc.tiles_x * pc.tiles_y;
  uint chunk = (n + lanes - 1u) / lanes;
  uint begin = min(n, lane * chunk);
  uint end = min(n, begin + chunk);
  uvec4 sum = uvec4(0u);
  for (uint k = begin; k < end; ++k) sum += load(k);
  s_sums[lane] = sum;
  barrier();
  if (lane == 0u) {
    uvec4 running = uvec4(0u);
    for (uint l = 0u; l < lanes; ++l) {
      uvec4 v = s_sums[l];
      s_sums[l] = running;
      running += v;
    }
    if (c_step == 0u) {
      uint room = pc.capacity - min(pc.capacity, counters.records);
      uint sites = min(running.y, room);
      counters.level_first = counters.records;
      counters.level_raw_first = counters.raw;
      counters.level_candidates = running.x;
      counters.level_selected = running.y;
      counters.level_sites = sites;
      if (running.y > room) counters.limit_reached = 1u;
      counters.records += sites;
      counters.raw += running.z;  // slots of sites past the capacity cut stay unused
      uint x = min(sites, pc.max_groups_x);
      counters.sample_groups = uvec4(x, x > 0u ? (sites + x - 1u) / x : 1u, 1u, 0u);
      counters.done = 0u;
    } else {
      tile_ranges[n] = running.x;
      counters.entries = running.x;
    }
  }
  barrier();
  uvec4 offset = s_sums[lane];
  for (uint k = begin; k < end; ++k) {
    uvec4 v = load(k);
    store(k, offset);
    offset += v;
  }
}
