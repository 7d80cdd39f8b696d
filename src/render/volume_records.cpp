#include "render/volume_records.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "render/cpu_shading.h"
#include "shared/volume_cache.h"

namespace icvk {

VolumeRecord finish_volume_record(glm::vec3 position, uint32_t medium, const float* sums, uint32_t samples) {
  VolumeRecord r;
  r.position = position;
  r.medium = medium;
  const float n = static_cast<float>(std::max(samples, 1u));
  auto v3 = [&](uint32_t at) { return glm::vec3(sums[at], sums[at + 1], sums[at + 2]); };
  for (uint32_t k = 0; k < 9; ++k) r.c[k] = v3(gpu::k_vc_sum_c + 3 * k) / n;
  const glm::vec3 lbar = r.c[0] * gpu::k_vc_y0;
  for (uint32_t k = 0; k < 27; ++k)
    r.grad[k] = (v3(gpu::k_vc_sum_grad + 3 * k) + v3(gpu::k_vc_sum_lbar + 3 * k) * lbar) / n;
  // The interior terms (volume_cache.h): grad L_i per channel from band 1 of the light scattered
  // along the segments, less its isotropic part M_1 Lbar, through the 3 x 3 flux map; then every
  // coefficient's share M_k grad L_i. A map too weak to invert (a thin medium, where the interior
  // terms are small anyway) leaves them out.
  glm::vec3 m[9];
  for (uint32_t k = 0; k < 9; ++k) m[k] = v3(gpu::k_vc_sum_interior + 3 * k) / n;
  glm::vec3 grad_li[3] = {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)};  // [axis], per channel
  for (int c = 0; c < 3; ++c) {
    glm::mat3 a(0.0f);  // a[j][i]: column j (axis), row i (band-1 coefficient)
    glm::vec3 b(0.0f);
    for (uint32_t i = 0; i < 3; ++i) {
      b[int(i)] = (sums[gpu::k_vc_sum_band1 + 3 * i + uint32_t(c)] / n) - m[1 + i][c] * lbar[c];
      for (uint32_t j = 0; j < 3; ++j) a[int(j)][int(i)] = sums[gpu::k_vc_sum_flux + 3 * (3 * i + j) + uint32_t(c)] / n;
    }
    const float scale = std::abs(a[0][2]) + std::abs(a[1][0]) + std::abs(a[2][1]);  // Y_1 is (y, z, x)
    if (!(scale > 0.0f) || std::abs(glm::determinant(a)) < 1e-3f * scale * scale * scale) continue;
    const glm::vec3 g = glm::inverse(a) * b;
    for (int axis = 0; axis < 3; ++axis) grad_li[axis][c] = g[axis];
  }
  for (uint32_t k = 0; k < 9; ++k)
    for (uint32_t axis = 0; axis < 3; ++axis) r.grad[3 * k + axis] += m[k] * grad_li[axis];
  r.rays = sums[gpu::k_vc_sum_rays];
  return r;
}

void set_volume_record_radius(VolumeRecord& r, float accuracy, float r_min, float r_max) {
  const glm::vec3 w(0.2126f, 0.7152f, 0.0722f);
  const float value = glm::dot(w, r.c[0]);
  const glm::vec3 g(glm::dot(w, r.grad[0]), glm::dot(w, r.grad[1]), glm::dot(w, r.grad[2]));
  const float slope = glm::length(g);
  r.radius = slope > 0.0f ? std::clamp(accuracy * std::max(value, 0.0f) / slope, r_min, r_max) : r_max;
}

std::vector<float> pack_volume_records(const std::vector<VolumeRecord>& records) {
  std::vector<float> out(records.size() * gpu::k_vc_record_floats, 0.0f);
  for (size_t i = 0; i < records.size(); ++i) {
    const VolumeRecord& r = records[i];
    float* f = out.data() + i * gpu::k_vc_record_floats;
    f[0] = r.position.x, f[1] = r.position.y, f[2] = r.position.z, f[3] = r.radius;
    f[4] = static_cast<float>(r.medium);
    for (uint32_t k = 0; k < 9; ++k)
      for (int c = 0; c < 3; ++c) f[gpu::k_vc_header_floats + 3 * k + c] = r.c[k][c];
    for (uint32_t k = 0; k < 27; ++k)
      for (int c = 0; c < 3; ++c)
        f[gpu::k_vc_header_floats + gpu::k_vc_coefficient_floats + 3 * k + c] = r.grad[k][c];
  }
  return out;
}

VolumeLookupGrid build_volume_lookup_grid(const std::vector<VolumeRecord>& records, uint32_t max_cells) {
  VolumeLookupGrid g;
  if (records.empty()) {
    g.first.assign(2, 0u);
    return g;
  }
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  float radius_sum = 0.0f;
  for (const VolumeRecord& r : records) {
    lo = glm::min(lo, r.position - r.radius);
    hi = glm::max(hi, r.position + r.radius);
    radius_sum += r.radius;
  }
  // Cells of the mean radius: a point's cell lists a few records beyond those that reach it (half
  // the mean radius made the fog room's march 1.5x slower, not faster).
  const glm::vec3 extent = glm::max(hi - lo, glm::vec3(1e-6f));
  float cell = std::max(radius_sum / float(records.size()), 1e-6f);
  auto cells_of = [&](float c) { return glm::uvec3(glm::max(glm::ceil(extent / c), glm::vec3(1.0f))); };
  while (uint64_t{cells_of(cell).x} * cells_of(cell).y * cells_of(cell).z > max_cells) cell *= 1.25f;
  g.origin = lo;
  g.cell = cell;
  g.dims = cells_of(cell);
  const size_t count = size_t{g.dims.x} * g.dims.y * g.dims.z;
  auto range = [&](const VolumeRecord& r, glm::uvec3& a, glm::uvec3& b) {
    const glm::vec3 fa = glm::floor((r.position - r.radius - g.origin) / cell);
    const glm::vec3 fb = glm::floor((r.position + r.radius - g.origin) / cell);
    a = glm::uvec3(glm::clamp(fa, glm::vec3(0.0f), glm::vec3(g.dims - 1u)));
    b = glm::uvec3(glm::clamp(fb, glm::vec3(0.0f), glm::vec3(g.dims - 1u)));
  };
  std::vector<uint32_t> counts(count + 1, 0u);
  for (const VolumeRecord& r : records) {
    glm::uvec3 a, b;
    range(r, a, b);
    for (uint32_t z = a.z; z <= b.z; ++z)
      for (uint32_t y = a.y; y <= b.y; ++y)
        for (uint32_t x = a.x; x <= b.x; ++x) ++counts[(size_t{z} * g.dims.y + y) * g.dims.x + x];
  }
  g.first.assign(count + 1, 0u);
  for (size_t c = 0; c < count; ++c) g.first[c + 1] = g.first[c] + counts[c];
  g.entries.assign(g.first[count], 0u);
  std::vector<uint32_t> cursor(g.first.begin(), g.first.end() - 1);
  for (uint32_t i = 0; i < records.size(); ++i) {
    glm::uvec3 a, b;
    range(records[i], a, b);
    for (uint32_t z = a.z; z <= b.z; ++z)
      for (uint32_t y = a.y; y <= b.y; ++y)
        for (uint32_t x = a.x; x <= b.x; ++x) g.entries[cursor[(size_t{z} * g.dims.y + y) * g.dims.x + x]++] = i;
  }
  return g;
}

uint64_t VolumeCoverage::key(glm::ivec3 c) {
  return (uint64_t(uint32_t(c.x) & 0x1fffffu) << 42) | (uint64_t(uint32_t(c.y) & 0x1fffffu) << 21) |
         uint64_t(uint32_t(c.z) & 0x1fffffu);
}

glm::ivec3 VolumeCoverage::cell_of(glm::vec3 x) const { return glm::ivec3(glm::floor(x / cell_)); }

void VolumeCoverage::add(glm::vec3 position, float radius, uint32_t medium) {
  if (radius > cell_) throw std::logic_error("VolumeCoverage: a radius larger than the cell");
  cells_[key(cell_of(position))].push_back({position, radius, medium});
}

float VolumeCoverage::weight(glm::vec3 x, uint32_t medium) const {
  const glm::ivec3 c = cell_of(x);
  float sum = 0.0f;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const auto it = cells_.find(key(c + glm::ivec3(dx, dy, dz)));
        if (it == cells_.end()) continue;
        for (const Entry& e : it->second)
          if (e.medium == medium) sum += gpu::vc_weight(e.position, e.radius, x);
      }
  return sum;
}

}  // namespace icvk
