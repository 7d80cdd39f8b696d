#include "view/pixel_inspector.h"

#include "ic/record_overlay.h"
#include "shared/bvh_layout.h"
#include "shared/ic_common.h"

namespace icvk::view {

PixelRecords pixel_records(const ViewSnapshot& s, uint32_t x, uint32_t y) {
  PixelRecords p;
  p.x = x, p.y = y;
  p.snapshot = &s;
  const RenderResult& r = s.result;
  if (!s.position_depth || !s.normal_material || x >= r.width || y >= r.height) return p;
  const size_t i = size_t{y} * r.width + x;
  const glm::vec4 nm = (*s.normal_material)[i];
  if (glm::floatBitsToUint(nm.w) == gpu::k_no_hit) return p;
  p.surface = true;
  p.position = glm::vec3((*s.position_depth)[i]);
  p.normal = glm::vec3(nm);
  p.records = records_at(r.ic_records, s.push, p.position, p.normal);
  glm::vec3 sum(0.0f);
  for (const RecordAtPoint& a : p.records) {
    p.levels.push_back(r.ic_records[a.index].level_flags & gpu::k_ic_level_mask);
    p.weight_sum += a.weight;
    sum += a.weight * a.value;
  }
  if (p.weight_sum > 0.0f) p.value = sum / p.weight_sum;
  return p;
}

std::vector<float> level_overlay(const ViewSnapshot& s, uint32_t level) {
  std::vector<gpu::IcRecord> of_level;
  for (const gpu::IcRecord& r : s.result.ic_records)
    if ((r.level_flags & gpu::k_ic_level_mask) == level) of_level.push_back(r);
  return record_overlay(s.result.color, s.frame, s.push.accuracy, of_level);
}

}  // namespace icvk::view
