// volume_records.h: the host's side of the volumetric radiance cache (shaders/shared/volume_cache.h):
// a record from its gather's sums, its radius, the records' packed floats and the world-space
// lookup grid the march reads, and the coverage test that places new records.
#pragma once
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <glm/glm.hpp>

namespace icvk {

struct VolumeRecord {
  glm::vec3 position{0.0f};
  float radius = 0.0f;
  uint32_t medium = 0;
  glm::vec3 c[9];       // SH coefficients of the incident radiance (bands 0..2), per channel
  glm::vec3 grad[27];   // d c_k / d axis: [3 k + axis]
  float rays = 0.0f;    // rays its gather traced
};

// The record at `position` in `medium` from the sum over its gather invocations of their
// k_vc_sum_floats floats, for `samples` samples: divides by the samples and adds the gradients'
// Lbar terms with Lbar = c_00 Y_00, the mean incident radiance (volume_cache.h, its header).
VolumeRecord finish_volume_record(glm::vec3 position, uint32_t medium, const float* sums, uint32_t samples);

// a L / |grad L| of the band-0 coefficient's luminance (the first-order change over the radius is
// a L), clamped to [r_min, r_max] (r_max with no gradient); sets radius.
void set_volume_record_radius(VolumeRecord& r, float accuracy, float r_min, float r_max);

// The records as the kernels read them: k_vc_record_floats each.
std::vector<float> pack_volume_records(const std::vector<VolumeRecord>& records);

// A uniform grid over the records' spheres; cell c lists (entries[first[c]], .. first[c + 1]) the
// records whose sphere's box meets it. At most max_cells cells.
struct VolumeLookupGrid {
  glm::vec3 origin{0.0f};
  float cell = 1.0f;
  glm::uvec3 dims{1u};
  std::vector<uint32_t> first;  // cells + 1
  std::vector<uint32_t> entries;
};
VolumeLookupGrid build_volume_lookup_grid(const std::vector<VolumeRecord>& records, uint32_t max_cells = 1u << 21);

// The records' sum of weights at a point (shared vc_weight), from a hash of cells of size
// `cell` (at least the largest radius added): what decides where a new record is needed.
class VolumeCoverage {
 public:
  explicit VolumeCoverage(float cell) : cell_(cell) {}
  void add(glm::vec3 position, float radius, uint32_t medium);
  float weight(glm::vec3 x, uint32_t medium) const;

 private:
  struct Entry {
    glm::vec3 position;
    float radius;
    uint32_t medium;
  };
  static uint64_t key(glm::ivec3 c);
  glm::ivec3 cell_of(glm::vec3 x) const;
  float cell_;
  std::unordered_map<uint64_t, std::vector<Entry>> cells_;
};

}  // namespace icvk
