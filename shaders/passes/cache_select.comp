#version 460
// cache_select: the level's record sites on the GPU, a deterministic stream compaction of the
// level's grid (pixels offset + k spacing, row-major: the order src/ic/cache_build_steps.cpp
// select_sites gives on the CPU).
//   step 0 (count):   each grid point's k_ic_select_* bits from the G-buffer, the coverage the
//                     splat just summed (result.w) and the pixels already taken; each workgroup's
//                     counts (candidates, sites, traced) into groups[].
//   step 1 (scatter): after cache_scan turned the counts into offsets, each site goes to
//                     sites[level_first + its rank] (rank = the group's offset + the sites before it
//                     in the group), is marked taken and, with the memo, gets its raw slot.
// Ranks come from the grid order alone, never from thread timing: the same sites every run.
#extension GL_GOOGLE_include_directive : require
#include "lib/cache_select.glsl"
