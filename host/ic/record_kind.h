// record_kind.h: what the cache's level loop (cache_builder.h) asks of a kind of record. The loop
// is the algorithm: coverage -> select sites -> sample records -> shape -> clamp -> bin, level
// after level, then interpolate and resolve; a kind supplies the pieces that differ:
//   - its site rule: where the candidate sites of a level are;
//   - its record struct, and a block of coefficients per record beside it;
//   - the kernels that sample, shape and interpolate it (the weight and the interpolation live in
//     the interpolation kernel's shared header), with the cache switches each one folds.
// The irradiance record (Ward; Ward & Heckbert; Hessian radii) is the first kind. A radiance
// record (hemispherical-harmonic coefficients per colour channel, DESIGN.md section 7) would set
// coefficient_bytes and its own kernels; a volume record would take SiteRule::CameraRay, its sites
// points along the camera rays, found by a world-space lookup rather than screen tiles.
#pragma once
#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "shared/ic_common.h"
#include "shared/types.h"

namespace icvk {

enum class SiteRule {
  PixelGrid,  // G-buffer pixels on a grid of halving spacing (surface records)
  CameraRay,  // points along camera rays (records in participating media; not built yet)
};

struct RecordKind {
  const char* name;
  SiteRule sites;
  uint32_t record_bytes;       // the record struct on the GPU
  uint32_t coefficient_bytes;  // per record, beside the struct (0: none)
  const char* select_kernel;   // coverage -> this level's sites (a deterministic compaction)
  const char* sample_kernel;   // one workgroup per site: the record
  uint32_t sample_lanes;       // its workgroup size
  uint32_t sample_switches;    // the k_ic_* bits it folds as specialization constants
  const char* shape_kernel;    // radii from raw records (run when the push constants ask for it)
  uint32_t shape_switches;
  const char* bin_kernel;      // footprints -> screen tiles
  const char* interpolate_kernel;  // the splat: weights and extrapolation at every pixel
  uint32_t interpolate_switches;
  const char* resolve_kernel;  // the image from the interpolated value
  uint32_t resolve_switches;
  // Whether records made with these push constants need the shape step (Hessian radii).
  bool (*needs_shape)(const gpu::IcPush& push);
};

// The irradiance record (gpu::IcRecord).
inline const RecordKind& irradiance_records() {
  static const RecordKind kind{
      "irradiance",
      SiteRule::PixelGrid,
      sizeof(gpu::IcRecord),
      0,
      "passes/cache_select",
      "passes/cache_sample",
      gpu::k_ic_record_lanes,
      gpu::k_ic_record_switches,
      "passes/cache_shape",
      gpu::k_ic_shape_switches,
      "passes/cache_bin",
      "passes/cache_splat",
      gpu::k_ic_splat_switches,
      "passes/cache_resolve",
      gpu::k_ic_resolve_switches,
      [](const gpu::IcPush& p) { return p.metric == gpu::k_ic_metric_hessian; },
  };
  return kind;
}

// The record kinds a scene needs, decided from its features as pbrt-v4's wavefront loop decides
// its kernels from haveMedia and haveSubsurface: irradiance records where surfaces reflect light
// diffusely. Radiance records (glossy surfaces) and volume records (participating media) join
// here; a kind not in the list gets no pass and no pipeline, so a diffuse scene never pays for
// them, and a scene where nothing reflects builds no records at all.
inline std::vector<const RecordKind*> record_kinds_for(const SceneFeatures& f) {
  std::vector<const RecordKind*> kinds;
  if (f.has_diffuse) kinds.push_back(&irradiance_records());
  return kinds;
}

}  // namespace icvk
