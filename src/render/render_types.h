// render_types.h: what a render is asked for and what it returns, shared by the GPU renderer
// (host/methods/renderer.h) and the CPU reference renderer (src/render/cpu_renderer.h).
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ic/ic_settings.h"
#include "render/texture_tables.h"
#include "scene/scene.h"
#include "shared/types.h"

namespace icvk {

enum class RenderMethod {
  PathTrace,  // "pt": the reference path tracer
  Direct,     // "direct": emission + direct lighting only (the direct pass, NEE + BSDF sampling, MIS)
  IrradianceCache,  // "ic": the direct pass per pixel + indirect light from the irradiance cache
};

// A cache's records as a render ends with them and another starts from them (a cache file's, an
// earlier view's): irradiance records, or radiance records with their coefficients.
struct CacheRecords {
  std::vector<gpu::IcRecord> records;  // in the scene tables' space (SceneTables::origin)
  uint32_t rc_order = 0;               // radiance records' HSH order; 0: irradiance records
  // Radiance records: rc_order^2 coefficients of gpu::k_rc_coefficient_floats floats each, per
  // record in the records' order (shared/rc_layout.h).
  std::vector<float> coefficients;
  std::string source;  // where they came from, for errors: the cache file's path
  size_t size() const { return records.size(); }
  bool empty() const { return records.empty(); }
};

struct RenderOptions {
  RenderMethod method = RenderMethod::PathTrace;
  uint32_t width = 512;
  uint32_t height = 512;
  uint32_t spp = 64;
  uint32_t seed = 0;
  uint32_t max_depth = 8;       // bounces: 1 = direct lighting only
  uint32_t rr_start_depth = 3;  // Russian roulette from this bounce on
  // GPU: samples per submission (0: automatic, from the image size). Images are bit-identical for
  // the same value; a different split rounds the running sums differently.
  uint32_t samples_per_submission = 0;
  IcSettings ic;  // method ic: the cache (spp is then the direct pass's samples per pixel)
  // Estimate each pixel's variance from the means of the submissions (at least 16 of them), and
  // stop once the image's relative standard error is at most target_rel_error (0: run all spp).
  bool variance = false;
  double target_rel_error = 0.0;
  // Path tracer: camera rays through the pixel centres instead of jittered over the pixel. The
  // G-buffer passes (direct, ic) always see the centre; a reference made this way measures them
  // without the aliasing at edges that anti-aliasing would count as their error.
  bool pixel_centres = false;
  // Method ic: records to start from (a cache file's, or an earlier view's). They are re-binned
  // for this camera, and the build adds records only where they leave pixels uncovered; with
  // ic_records_only, none at all. Radiance records must be of the order this render makes.
  std::shared_ptr<const CacheRecords> ic_initial_records;
  bool ic_records_only = false;
};

// The bounces a render follows: the direct method stops after one whatever max_depth says.
inline uint32_t effective_max_depth(const RenderOptions& o) {
  return o.method == RenderMethod::Direct ? 1u : o.max_depth;
}

// Options from the scene's own render settings and camera resolution.
RenderOptions default_render_options(const Scene& scene);

// The cache's per-pixel direct pass takes at most this many samples unless asked otherwise: the
// scene's spp is sized for the path tracer, and the cache's point is its speed. 16; on a scene
// with glossy materials 64, since the direct light of glossy highlights is noisier: on the glossy
// box at 96^2 64 spp cost 0.2 s more and cut the glossy surfaces' error from 17.8 % to 13.2 %
// (docs/radiance-cache.md).
uint32_t ic_default_direct_spp(const Scene& scene);

// Per-pass GPU time (from timestamps), summed over the render.
struct PassTime {
  std::string name;
  double ms = 0.0;
  uint32_t dispatches = 0;
};

// The entry of `passes` named `name`, or null.
const PassTime* find_pass(const std::vector<PassTime>& passes, std::string_view name);
// Adds `ms` to the entry named `name` (counting one more run), creating it first if needed.
void add_pass_ms(std::vector<PassTime>& passes, std::string_view name, double ms);

// A pipeline a render dispatched for the first time: its kernel, its specialization constants
// ("id=value,..."; shared/layout.h ICVK_SPEC_*) and the wall time of the pass it was first
// dispatched in, its compile included where the driver compiles there (lavapipe; -1 when not
// measured). Against the pass's later dispatches (the GPU pass table) it shows the compile.
struct CompiledPipeline {
  std::string kernel;
  std::string constants;
  double first_dispatch_ms = -1.0;
};

// Method ic on a glossy scene, per material with a glossy lobe: what serves its non-Lambertian
// rest (radiance records of an order, or the path-traced rest and why), and its pixels on each side.
struct RcMaterialStats {
  uint32_t material = 0;      // the scene's material index
  uint32_t order = 0;         // radiance records' order for it (0: path-traced rest)
  std::string why_not;        // when order is 0: "too glossy for order 10", "--no-radiance-cache", ...
  uint32_t served_pixels = 0;  // pixels the records serve
  uint32_t traced_pixels = 0;  // pixels whose rest is path-traced (all of them when order is 0)
  bool textured = false;       // its lobe varies over the surface (a textured roughness, albedo or metallic)
  float roughness_lo = 0.0f;   // the roughness over its surface
  float roughness_hi = 0.0f;
  float min_roughness = 0.0f;  // served: pixels below this roughness keep the path-traced rest
};

// Images are width*height pixels, row-major from the top-left.
struct RenderResult {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<float> color;     // RGB: the estimate of pixel radiance
  std::vector<float> direct;    // RGB: emission seen directly + light after one bounce
  std::vector<float> indirect;  // RGB: color - direct (two or more bounces)
  // RGB, scenes with media only (else empty): the part of color whose first vertex from the
  // camera scattered in a medium (the light the media scatter toward the camera).
  std::vector<float> volume;
  std::vector<float> albedo;    // RGB of the surface seen through the pixel centre (0 on a miss)
  std::vector<float> normal;    // RGB: shading normal facing the camera (0 on a miss)
  std::vector<float> depth;     // 1 channel: distance along the camera ray (+inf on a miss)
  std::vector<uint32_t> material;  // per pixel: the scene material seen (gpu::k_no_hit on a miss)
  uint32_t samples_done = 0;    // per pixel; < spp when interrupted
  uint64_t rays = 0;            // rays traced (camera, bounce and shadow rays)
  bool interrupted = false;
  double wall_ms = 0.0;
  double compile_ms = 0.0;      // first dispatches (pipeline compilation) when measurable
  std::vector<PassTime> passes;
  std::vector<CompiledPipeline> compiled;  // pipelines this render dispatched first
  double gpu_idle_ms = 0.0;     // GPU time between passes within submissions (timestamp gaps)
  std::string device;           // "llvmpipe (LLVM 15...)" or "cpu (2 threads)"
  TextureTableStats textures;   // the textures on the device (fitted to the budget)
  // With RenderOptions::variance: per value (RGB), the variance of the pixel's estimate (of the
  // mean, not of one sample), of the colour and of the indirect light; and the image's relative
  // standard error (src/render/render_output.h).
  std::vector<float> color_variance, indirect_variance;
  double rel_std_error = 0.0;

  // Method ic only. Per pixel: the interpolated irradiance E the cache gives (RGB; indirect unless
  // the cache holds direct light too), the sum of record weights (1 channel), and the record
  // overlay (RGB: the image with record centres and footprint circles drawn over it).
  std::vector<float> ic_irradiance, ic_coverage, ic_overlay;
  std::vector<gpu::IcRecord> ic_records;
  // Radiance records (order ic.rc_order): CacheRecords::coefficients. Headless renders only (for
  // --cache-out); the preview keeps its records through CacheSteps::records().
  std::vector<float> ic_coefficients;
  std::vector<RcMaterialStats> rc_materials;  // glossy scenes: per glossy material
  IcStats ic;
  std::vector<PassTime> host_passes;  // CPU-side steps of the cache build (ms of wall time)
  // Wall time of the cache (build, splat, resolve), and the GPU time of its passes in it: the
  // rest is what the GPU waited for (the host, submissions, first-dispatch compiles).
  double ic_wall_ms = 0.0, ic_gpu_ms = 0.0;
};

// Called after every sample pass with the samples done so far and rays traced; returning false
// stops the render early (the result then holds the samples done).
using RenderProgress = std::function<bool(uint32_t samples_done, uint64_t rays)>;

// Called as the irradiance cache is built: `level` levels of `levels` done, `records` made so far
// and the rays they traced; returning false stops the build (the render then finishes with the
// records made).
using CacheProgress = std::function<bool(uint32_t level, uint32_t levels, uint32_t records, uint64_t rays)>;

}  // namespace icvk
