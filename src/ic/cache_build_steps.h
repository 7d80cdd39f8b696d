// cache_build_steps.h: the host-side steps of the two-pass cache build (host/ic/cache_builder.cpp
// runs them between its GPU passes): choosing record sites from the coverage, binning record
// footprints into screen tiles, and neighbour clamping. All deterministic: the same inputs give the
// same output on any thread count.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "shared/types.h"

namespace icvk {

// Pixels on the grid x, y = offset + multiples of spacing (the build's levels use offset
// spacing / 2) with a surface (normal_material.w != k_no_hit and some albedo) whose coverage
// (weight sum) is below threshold, in row-major order, skipping and then marking pixels in
// `taken` (optional, one byte per pixel). `candidates` returns how many surface pixels the grid had.
std::vector<uint32_t> select_sites(uint32_t width, uint32_t height, uint32_t spacing, uint32_t offset, float threshold,
                                   const std::vector<glm::vec4>& coverage, const std::vector<glm::vec4>& normal_material,
                                   const std::vector<glm::vec4>& albedo_emission, std::vector<uint8_t>* taken,
                                   uint32_t& candidates);

// Records' screen footprints binned into k_ic_tile_size tiles, in CSR form: tile t's records are
// entries[offsets[t] .. offsets[t + 1]), in increasing record order.
struct TileBins {
  uint32_t tiles_x = 0, tiles_y = 0;
  std::vector<uint32_t> offsets;
  std::vector<uint32_t> entries;
};
TileBins bin_records(const gpu::FrameUniforms& frame, float accuracy, const std::vector<gpu::IcRecord>& records);

// Neighbour clamping (Krivanek et al. 2006, as in Mitsuba; REFERENCE.md a.4): the triangle
// inequality R_i <= R_j + |x_i - x_j| on the unclamped radii, then each radius clamped to its own
// [radius_min, radius_max]. Euclidean distance obeys the triangle inequality, so one pass of
// R_i = min_j (R_j + d_ij) over the original radii is already the fixpoint, and a minimum does not
// depend on the order it is taken in. `scene_size` (the scene's bounding diameter) bounds the
// search: every record lies within it. Returns how many records it shortened.
uint32_t neighbor_clamp(std::vector<gpu::IcRecord>& records, float scene_size);

}  // namespace icvk
