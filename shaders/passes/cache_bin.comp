#version 460
// cache_bin: the records' screen footprints binned into k_ic_tile_size tiles on the GPU, the CSR
// lists the splat reads: tile t's records are tile_entries[tile_ranges[t] .. tile_ranges[t + 1])
// in increasing record order, the same lists src/ic/cache_build_steps.cpp bin_records makes.
//   step 0 (count): each record's tile rectangle (shared/ic_footprint.h) into tile_rects[], and
//                   an entry counted in every tile it covers (integer atomics: the counts do not
//                   depend on their order).
//   (cache_scan step 1 makes the offsets and cursors.)
//   step 1 (fill):  each record appended to its tiles' lists (in whatever order the atomics run);
//   step 2 (sort):  each tile's list sorted by record index, which makes it deterministic.
// Entries past counters.entries_capacity are not written; the host sees the count, grows the
// buffer and bins again.
#extension GL_GOOGLE_include_directive : require
#include "shared/layout.h"
#include "shared/types.h"
#include "shared/ic_footprint.h"

layout(local_size_x_id = ICVK_SPEC_LOCAL_SIZE_X) in;
#include "lib/invocation.glsl"
layout(constant_id = ICVK_SPEC_IC_STEP) const uint c_step = 0u;
layout(push_constant) uniform Push { IcStepPush pc; };
layout(std140, binding = ICVK_BINDING_FRAME) uniform Frame { FrameUniforms frame; };
layout(std430, binding = ICVK_BINDING_IC_RECORDS) readonly buffer Records { IcRecord records[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_RANGES) readonly buffer Ranges { uint tile_ranges[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_ENTRIES) buffer Entries { uint tile_entries[]; };
layout(std430, binding = ICVK_BINDING_IC_COUNTERS) readonly buffer Counters { IcCounters counters; };
layout(std430, binding = ICVK_BINDING_IC_TILE_RECTS) buffer Rects { uvec4 tile_rects[]; };
layout(std430, binding = ICVK_BINDING_IC_TILE_CURSOR) buffer Cursor { uint tile_cursor[]; };

void main() {
  uint i = flat_invocation_index();
  if (c_step == 2u) {
    if (i >= pc.tiles_x * pc.tiles_y) return;
    uint begin = tile_ranges[i];
    uint end = tile_ranges[i + 1u];
    if (end > counters.entries_capacity) return;  // not filled: the host bins again
    // Insertion sort: a tile holds tens to a few hundred records, mostly in order already.
    for (uint k = begin + 1u; k < end; ++k) {
      uint v = tile_entries[k];
      uint j = k;
      while (j > begin && tile_entries[j - 1u] > v) {
        tile_entries[j] = tile_entries[j - 1u];
        --j;
      }
      tile_entries[j] = v;
    }
    return;
  }
  if (i >= counters.records) return;
  uvec4 t;
  if (c_step == 0u) {
    t = ic_record_tile_rect(frame, pc.accuracy, records[i], pc.tiles_x, pc.tiles_y);
    tile_rects[i] = t;
  } else {
    t = tile_rects[i];
  }
  for (uint ty = t.y; ty <= t.w; ++ty) {
    for (uint tx = t.x; tx <= t.z; ++tx) {
      uint tile = ty * pc.tiles_x + tx;
      if (c_step == 0u) {
        atomicAdd(tile_cursor[tile], 1u);
      } else {
        uint slot = atomicAdd(tile_cursor[tile], 1u);
        if (slot < counters.entries_capacity) tile_entries[slot] = i;
      }
    }
  }
}
