// radiance_tables.h: what a glossy scene's radiance records are resolved through, decided and
// uploaded once per render (docs/radiance-cache.md):
//   - per material, its order (rc_order_for: the lowest order whose reflection error on a 20 degree
//     cap of light is within 2 %, or --rc-order) and its BSDF table (src/rc/bsdf_projection.h);
//     a material the records cannot serve (too glossy for order 10, or Lambertian) gets order 0
//     and keeps its path-traced rest;
//   - a textured lobe's table spans the roughness its texture takes, in slices, from the lowest
//     roughness an order up to 10 serves (glossier pixels keep the path-traced rest), and holds
//     the corners of albedo and metallic when those vary (rc_layout.h RcBsdfTable);
//   - the records' order, the largest served one (each material reads the first order^2);
//   - the tilt matrices of that order (src/rc/hsh_rotation.h).
// The GPU buffers are the radiance kind's bindings (shared/layout.h ICVK_BINDING_RC_*).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "ic/ic_settings.h"
#include "rc/bsdf_projection.h"
#include "render/scene_tables.h"
#include "shared/rc_layout.h"
#include "vk/buffer.h"

namespace icvk {

// The decision alone (no GPU): which materials radiance records serve, at which order.
struct RadiancePlan {
  std::vector<uint32_t> material_order;  // per material: 0 = not served by radiance records
  std::vector<std::string> why_not;      // per material: why it is not served ("" when it is)
  std::vector<bool> glossy;              // per material: a non-Lambertian lobe (served or path-traced)
  std::vector<BsdfTableShape> shapes;    // per served material: its table
  std::vector<float> roughness_lo, roughness_hi;  // per material: the roughness over its surface
  std::vector<bool> textured;            // per material: its lobe varies over the surface
  uint32_t order = 0;                    // the records' order (0: no radiance records at all)
  bool any_unserved_glossy = false;      // a glossy material (or a textured one's glossiest pixels) keeps its path-traced rest
  double plan_ms = 0.0;                  // choosing the orders (rc_order_for), on the host
};
RadiancePlan plan_radiance_records(const SceneTables& tables, const IcSettings& settings);

struct RadianceTables {
  RadianceTables(vk::Context& ctx, const SceneTables& tables, const RadiancePlan& plan);
  uint32_t order = 0;
  size_t table_bytes = 0;  // the BSDF tables on the device
  size_t tilt_bytes = 0;   // the tilt matrices
  double tabulate_ms = 0.0;
  vk::Buffer materials, texels, tilts;
};

}  // namespace icvk
