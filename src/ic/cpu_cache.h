// cpu_cache.h: the CPU reference of the cache kernels, on the same shared code
// (shared/ic_gather.h, ic_gradients.h, ic_interpolate.h): records made the way cache_sample.comp
// makes them (the same strata, the same lane split and order of sums), and the splat's per-pixel
// interpolation for given records.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "ic/cache_build_steps.h"
#include "render/scene_tables.h"
#include "shared/rc_layout.h"
#include "shared/types.h"

namespace icvk {

// The G-buffer the cache reads, per pixel (shared/path_tracer.h GBufferTexel fields).
struct GBufferView {
  const std::vector<glm::vec4>* position_depth = nullptr;
  const std::vector<glm::vec4>* normal_material = nullptr;
  const std::vector<glm::vec4>* geometry_cone = nullptr;
};

// A record as the cache uses it from one as the record kernel writes it: Hessian records are
// written raw and shaped here (shared/ic_hessian_record.h); split-sphere records are final already.
gpu::IcRecord shape_record(const gpu::IcRecord& raw, const gpu::IcPush& push);

// Records for `sites` (pixel indices), as cache_sample.comp computes them and shape_record shapes them; rays[i] gets record i's ray count.
// With `rc_order` > 0 and `coefficients`, also the radiance records' coefficients as rc_sample.comp
// writes them (rc_order^2 per record, gpu::k_rc_coefficient_floats floats each).
std::vector<gpu::IcRecord> cpu_records(const SceneTables& tables, const gpu::FrameUniforms& frame, const gpu::IcPush& push,
                                       const GBufferView& g, const std::vector<uint32_t>& sites, uint32_t level,
                                       std::vector<uint32_t>* rays = nullptr, uint32_t rc_order = 0,
                                       std::vector<float>* coefficients = nullptr);

// One record from radiance and distance supplied per stratum by `radiance(local direction) ->
// vec4(L, distance)`, with jitter from the same random numbers as the kernels: the gradient
// formulas alone, for tests against analytic irradiance. `t`, `b`, `normal` is the frame.
gpu::IcRecord cpu_record_from(const std::function<glm::vec4(const glm::vec3& local_dir)>& radiance, uint32_t m, uint32_t n,
                              const glm::vec3& position, const glm::vec3& normal, uint32_t site, uint32_t seed,
                              const gpu::IcPush& push);

// The splat at every pixel: xyz E (or the fallback), w the weight sum, as cache_splat.comp.
std::vector<glm::vec4> cpu_splat(const gpu::FrameUniforms& frame, const gpu::IcPush& push, const GBufferView& g,
                                 const std::vector<gpu::IcRecord>& records, const TileBins& bins, bool with_value);

// One record's part in the interpolation at a point (the preview's pixel inspector): the same
// weight and extrapolated value as the splat (shared/ic_interpolate.h).
struct RecordAtPoint {
  uint32_t index = 0;  // in `records`
  float weight = 0.0f;
  glm::vec3 value{0.0f};  // E_i extrapolated to the point (with gradients when the push says so)
};
// Every record with a positive weight at (x, n), heaviest first.
std::vector<RecordAtPoint> records_at(const std::vector<gpu::IcRecord>& records, const gpu::IcPush& push, const glm::vec3& x,
                                      const glm::vec3& n);

// Over strata given directly (an M x N gather's radiance and distance, and sample directions,
// row-major by ring), on the shared code with the same accessors as the record kernel's CPU twin:
// the irradiance record's sums (ic_add_sample, then ic_add_walls; ic_gradients.h's IcSums, the
// irradiance and rotational sums still without their pi / (MN)), and a radiance record's
// coefficient (l, m) (rc_record.h).
struct StrataSums {
  glm::vec3 irradiance;
  glm::vec3 rot[3];    // per channel
  glm::vec3 trans[3];  // per channel
};
StrataSums cpu_ic_sums(const std::vector<glm::vec4>& strata, const std::vector<glm::vec3>& dirs, uint32_t m, uint32_t n);
gpu::RcCoefficient cpu_rc_coefficient(const std::vector<glm::vec4>& strata, const std::vector<glm::vec3>& dirs,
                                      uint32_t m, uint32_t n, int l, int mm);

}  // namespace icvk
