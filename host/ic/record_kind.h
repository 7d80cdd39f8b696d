// record_kind.h: what the cache's level loop (cache_builder.h) asks of a kind of record. The loop
// is the algorithm: coverage -> select sites -> sample records -> shape -> clamp -> bin, level
// after level, then interpolate and resolve; a kind supplies the pieces that differ:
//   - its site rule: where the candidate sites of a level are;
//   - its record struct, and a block of coefficients per record beside it;
//   - the kernels that sample, shape and interpolate it (the weight and the interpolation live in
//     the interpolation kernel's shared header), with the cache switches each one folds.
// The irradiance record (Ward; Ward & Heckbert; Hessian radii) is the first kind. The radiance
// record (glossy scenes) is an irradiance record with order^2 hemispherical-harmonic coefficients
// beside it (docs/radiance-cache.md): its own record kernel, and a reflect kernel that resolves
// each pixel with its own view direction. A volume record would take SiteRule::CameraRay, its
// sites points along the camera rays, found by a world-space lookup rather than screen tiles.
#pragma once
#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "shared/ic_common.h"
#include "shared/rc_layout.h"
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
  uint32_t coefficient_bytes;  // per coefficient, order^2 of them per record beside the struct (0: none)
  const char* select_kernel;   // coverage -> this level's sites (a deterministic compaction)
  const char* sample_kernel;   // one workgroup per site: the record
  uint32_t sample_lanes;       // its workgroup size
  uint32_t sample_switches;    // the k_ic_* bits it folds as specialization constants
  const char* shape_kernel;    // radii from raw records (run when the push constants ask for it)
  uint32_t shape_switches;
  const char* bin_kernel;      // footprints -> screen tiles
  const char* interpolate_kernel;  // the splat: weights and extrapolation at every pixel
  uint32_t interpolate_switches;
  const char* reflect_kernel;  // view-dependent records: the light each pixel reflects (nullptr: none)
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
      nullptr,
      "passes/cache_resolve",
      gpu::k_ic_resolve_switches,
      [](const gpu::IcPush& p) { return p.metric == gpu::k_ic_metric_hessian; },
  };
  return kind;
}

// The radiance record (gpu::IcRecord and its RcCoefficients, shared/rc_layout.h). Its weight,
// shape and bins are the irradiance record's, its sites too but for the served glossy lobes
// without a Lambertian part (rc_select); cache_splat interpolates its irradiance (the coverage,
// and E for the Lambertian pixels), rc_splat the light glossy pixels reflect.
inline const RecordKind& radiance_records() {
  static const RecordKind kind = [] {
    RecordKind k = irradiance_records();
    k.name = "radiance";
    k.coefficient_bytes = gpu::k_rc_coefficient_floats * sizeof(float);
    k.select_kernel = "passes/rc_select";
    k.sample_kernel = "passes/rc_sample";
    k.reflect_kernel = "passes/rc_splat";
    k.resolve_kernel = "passes/rc_resolve";
    k.resolve_switches = 0u;  // no --ic-cache-direct on glossy scenes
    return k;
  }();
  return kind;
}

// The record kind a scene needs, decided from its features as pbrt-v4's wavefront loop decides
// its kernels from haveMedia and haveSubsurface: radiance records where glossy materials are
// served by them (radiance_order > 0, host/ic/radiance_tables.h), else irradiance records where
// surfaces reflect light diffusely, else none (nothing reflects: no record pass, no pipeline).
// A kind not chosen gets no pass and no pipeline, so a diffuse scene never pays for radiance
// records. Volume records (participating media) join here.
inline const RecordKind* record_kind_for(const SceneFeatures& f, uint32_t radiance_order) {
  if (radiance_order > 0) return &radiance_records();
  if (f.has_diffuse) return &irradiance_records();
  return nullptr;
}

}  // namespace icvk
