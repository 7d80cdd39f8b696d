// pixel_inspector.h: the preview's views of a cache image's records: for a clicked pixel, the
// records that reach its G-buffer point with their weights and extrapolated values (computed on
// the CPU with the splat's own weight function: shared/ic_interpolate.h through
// src/ic/cpu_cache.h); and the record overlay of one level alone.
#pragma once
#include <cstdint>
#include <vector>

#include "ic/cpu_cache.h"
#include "view/progressive_renderer.h"

namespace icvk::view {

struct PixelRecords {
  uint32_t x = 0, y = 0;  // the image pixel
  bool surface = false;   // a surface point (not the sky) of a cache image
  glm::vec3 position{0.0f}, normal{0.0f};
  std::vector<RecordAtPoint> records;  // heaviest first
  std::vector<uint32_t> levels;        // each record's coarse-to-fine level
  float weight_sum = 0.0f;
  glm::vec3 value{0.0f};  // sum w_i E_i / sum w_i (the splat's value before the fallback)
  const ViewSnapshot* snapshot = nullptr;  // the image it was computed for
};

// The records at pixel (x, y) of `s` (a cache image; otherwise surface is false).
PixelRecords pixel_records(const ViewSnapshot& s, uint32_t x, uint32_t y);

// The record overlay (src/ic/record_overlay.h) of the records of coarse-to-fine level `level`
// only, over the snapshot's image (RGB, the size of the image).
std::vector<float> level_overlay(const ViewSnapshot& s, uint32_t level);

}  // namespace icvk::view
