#include "rc/record_reads.h"

#include <vector>

namespace icvk {
namespace {
// What the accessors read during one call (thread_local: tests may run reads in parallel).
struct Reads {
  const std::vector<glm::vec4>* table = nullptr;
  const std::vector<float>* tilts = nullptr;
  const RecordCoefficients* record = nullptr;
  const glm::vec3* mu = nullptr;
};
thread_local Reads t_reads;
}  // namespace
}  // namespace icvk

namespace icvk::gpu {
inline vec4 rc_bsdf_texel(uint index) { return (*icvk::t_reads.table)[index]; }
inline vec3 rc_record_mu(uint, uint index) { return icvk::t_reads.mu[index]; }
inline vec3 rc_record_trans_x(uint, uint index) { return icvk::t_reads.record->trans_x[index]; }
inline vec3 rc_record_trans_y(uint, uint index) { return icvk::t_reads.record->trans_y[index]; }
inline vec3 rc_record_rot_x(uint, uint index) { return icvk::t_reads.record->rot_x[index]; }
inline vec3 rc_record_rot_y(uint, uint index) { return icvk::t_reads.record->rot_y[index]; }
inline float rc_tilt_entry(uint index) { return (*icvk::t_reads.tilts)[index]; }
}  // namespace icvk::gpu

#include "shared/rc_rotate.h"

namespace icvk {

glm::vec3 table_reflected(const BsdfTable& table, const gpu::RcLobe& lobe, glm::vec3 wo,
                          const glm::vec3 (&mu)[gpu::k_hsh_max_count]) {
  t_reads = Reads{&table.texels, nullptr, nullptr, mu};
  glm::vec3 l = gpu::rc_reflected(table.header, lobe, wo, 0u);
  t_reads = Reads{};
  return l;
}

glm::vec3 rotated_reflected(const BsdfTable& table, const TiltTable& tilts, const gpu::RcLobe& lobe, glm::vec3 wo,
                            const RecordCoefficients& record, const glm::mat3& record_frame,
                            const glm::mat3& query_frame, glm::vec2 offset) {
  t_reads = Reads{&table.texels, &tilts.entries, &record, record.mu};
  gpu::RcEuler e = gpu::rc_euler(record_frame[0], record_frame[1], record_frame[2], query_frame[0], query_frame[1],
                                 query_frame[2]);
  glm::vec3 l = gpu::rc_reflected_rotated(table.header, tilts.header, lobe, wo, 0u, e, offset, gpu::rc_no_gradient_cap());
  t_reads = Reads{};
  return l;
}

}  // namespace icvk
