#include "ic/cache_build_steps.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "shared/bvh_layout.h"
#include "shared/ic_common.h"
#include "shared/ic_footprint.h"

namespace icvk {

std::vector<uint32_t> select_sites(uint32_t width, uint32_t height, uint32_t spacing, uint32_t offset, float threshold,
                                   const std::vector<glm::vec4>& coverage, const std::vector<glm::vec4>& normal_material,
                                   const std::vector<glm::vec4>& albedo_emission, std::vector<uint8_t>* taken,
                                   uint32_t& candidates) {
  std::vector<uint32_t> sites;
  candidates = 0;
  for (uint32_t y = offset; y < height; y += spacing) {
    for (uint32_t x = offset; x < width; x += spacing) {
      const uint32_t i = y * width + x;
      if (taken && (*taken)[i]) continue;  // a pixel is a site once (its record would be the same)
      if (glm::floatBitsToUint(normal_material[i].w) == gpu::k_no_hit) continue;
      const glm::vec4 a = albedo_emission[i];
      if (gpu::reflects_nothing(glm::vec3(a))) continue;  // nothing reflects: E is never used
      ++candidates;
      if (coverage[i].w < threshold) {
        sites.push_back(i);
        if (taken) (*taken)[i] = 1;
      }
    }
  }
  return sites;
}

TileBins bin_records(const gpu::FrameUniforms& frame, float accuracy, const std::vector<gpu::IcRecord>& records) {
  TileBins b;
  const uint32_t ts = gpu::k_ic_tile_size;
  b.tiles_x = (frame.width + ts - 1) / ts;
  b.tiles_y = (frame.height + ts - 1) / ts;
  const size_t tiles = size_t{b.tiles_x} * b.tiles_y;
  // Two passes: count, then fill in record order (a counting sort, so entries stay ordered).
  std::vector<glm::uvec4> rects(records.size());
  std::vector<uint32_t> counts(tiles + 1, 0);
  for (size_t r = 0; r < records.size(); ++r) {
    const glm::uvec4 t = gpu::ic_record_tile_rect(frame, accuracy, records[r], b.tiles_x, b.tiles_y);
    rects[r] = t;
    for (uint32_t ty = t.y; ty <= t.w; ++ty)
      for (uint32_t tx = t.x; tx <= t.z; ++tx) ++counts[size_t{ty} * b.tiles_x + tx + 1];
  }
  for (size_t t = 0; t < tiles; ++t) counts[t + 1] += counts[t];
  b.offsets = counts;
  b.entries.resize(counts[tiles]);
  std::vector<uint32_t> fill(counts.begin(), counts.end() - 1);
  for (size_t r = 0; r < records.size(); ++r) {
    const glm::uvec4 t = rects[r];
    for (uint32_t ty = t.y; ty <= t.w; ++ty)
      for (uint32_t tx = t.x; tx <= t.z; ++tx) b.entries[fill[size_t{ty} * b.tiles_x + tx]++] = static_cast<uint32_t>(r);
  }
  return b;
}

namespace {
struct CellKey {
  size_t operator()(const glm::ivec3& c) const {
    return size_t((int64_t(c.x) * 73856093) ^ (int64_t(c.y) * 19349663) ^ (int64_t(c.z) * 83492791));
  }
};
}  // namespace

uint32_t neighbor_clamp(std::vector<gpu::IcRecord>& records, float scene_size) {
  if (records.size() < 2 || !(scene_size > 0.0f)) return 0;
  std::vector<float> original(records.size());
  for (size_t i = 0; i < records.size(); ++i) original[i] = records[i].radius_unclamped;
  // Only a neighbour closer than R_i can shorten R_i, and every record lies within the scene, so
  // searching min(R_i, scene size) around each record is exact. Grid cells of about the median
  // radius (but no finer than 1/32 of the scene, which bounds the cells a large record visits).
  std::vector<float> sorted(original);
  std::nth_element(sorted.begin(), sorted.begin() + long(sorted.size() / 2), sorted.end());
  const float cell = std::max(std::min(sorted[sorted.size() / 2], scene_size), scene_size / 32.0f);
  // Clamped before the conversion to int: a record far outside the scene (a damaged or hostile
  // cache file: tests/fuzz/regressions/cache_file) must not overflow it. Such a record shares the
  // edge cells with others and is only ever compared by its true distance.
  auto cell_of = [&](const glm::vec3& p) { return glm::ivec3(glm::clamp(glm::floor(p / cell), glm::vec3(-1e9f), glm::vec3(1e9f))); };
  std::unordered_map<glm::ivec3, std::vector<uint32_t>, CellKey> grid;
  for (size_t i = 0; i < records.size(); ++i) grid[cell_of(records[i].position)].push_back(static_cast<uint32_t>(i));
  uint32_t shortened = 0;
  for (size_t i = 0; i < records.size(); ++i) {
    gpu::IcRecord& r = records[i];
    float ri = original[i];
    const float reach = std::min(ri, scene_size);
    const glm::ivec3 lo = cell_of(r.position - glm::vec3(reach)), hi = cell_of(r.position + glm::vec3(reach));
    for (int z = lo.z; z <= hi.z; ++z)
      for (int y = lo.y; y <= hi.y; ++y)
        for (int x = lo.x; x <= hi.x; ++x) {
          const auto it = grid.find(glm::ivec3(x, y, z));
          if (it == grid.end()) continue;
          for (uint32_t j : it->second) {
            if (j != i) ri = std::min(ri, original[j] + glm::length(r.position - records[j].position));
          }
        }
    const float clamped = std::clamp(ri, r.radius_min, r.radius_max);
    if (clamped < r.radius) {
      r.radius_v = r.radius_v == r.radius ? clamped : r.radius_v * (clamped / r.radius);  // an ellipse keeps its shape
      r.radius = clamped;
      r.level_flags |= gpu::k_ic_record_neighbor_clamped;
      ++shortened;
    }
  }
  return shortened;
}

}  // namespace icvk
