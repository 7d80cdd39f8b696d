// record_reads.h: the shaders' reads of radiance records (shaders/shared/rc_bsdf.h, rc_rotate.h)
// on the CPU, for tests and the CPU twin: the accessors those headers ask for point at host
// arrays for the length of one call.
#pragma once

#include <glm/glm.hpp>

#include "rc/bsdf_projection.h"
#include "rc/hsh_rotation.h"
#include "shared/hsh.h"

namespace icvk {

// L_o(wo) through the table from a record's mu in the frame wo is given in (rc_reflected), for
// the pixel's lobe (a float: the plain lobe of that roughness).
glm::vec3 table_reflected(const BsdfTable& table, const gpu::RcLobe& lobe, glm::vec3 wo,
                          const glm::vec3 (&mu)[gpu::k_hsh_max_count]);
inline glm::vec3 table_reflected(const BsdfTable& table, float roughness, glm::vec3 wo,
                                 const glm::vec3 (&mu)[gpu::k_hsh_max_count]) {
  return table_reflected(table, gpu::rc_plain_lobe(roughness), wo, mu);
}

// A record's coefficients: mu (L cos), its translational gradients and its rotational gradients
// (L w_x, L w_y), rc_record.h.
struct RecordCoefficients {
  glm::vec3 mu[gpu::k_hsh_max_count] = {};
  glm::vec3 trans_x[gpu::k_hsh_max_count] = {};
  glm::vec3 trans_y[gpu::k_hsh_max_count] = {};
  glm::vec3 rot_x[gpu::k_hsh_max_count] = {};
  glm::vec3 rot_y[gpu::k_hsh_max_count] = {};
};

// rc_reflected_rotated on the CPU: L_o at wo (in the query's frame, columns t, b, n) from a record
// in its frame, `offset` away along its tangent and bitangent.
glm::vec3 rotated_reflected(const BsdfTable& table, const TiltTable& tilts, const gpu::RcLobe& lobe, glm::vec3 wo,
                            const RecordCoefficients& record, const glm::mat3& record_frame,
                            const glm::mat3& query_frame, glm::vec2 offset = glm::vec2(0.0f));
inline glm::vec3 rotated_reflected(const BsdfTable& table, const TiltTable& tilts, float roughness, glm::vec3 wo,
                                   const RecordCoefficients& record, const glm::mat3& record_frame,
                                   const glm::mat3& query_frame, glm::vec2 offset = glm::vec2(0.0f)) {
  return rotated_reflected(table, tilts, gpu::rc_plain_lobe(roughness), wo, record, record_frame, query_frame, offset);
}

}  // namespace icvk
