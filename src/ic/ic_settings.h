// ic_settings.h: what an irradiance-cache render is asked for (the `--ic-*` options), with the
// defaults of REFERENCE.md e.6 tuned on the Cornell box (docs/irradiance-cache.md), and what the
// build reports.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "shared/types.h"

namespace icvk {

enum class IcMetric { Ward, TabellionLamorlette, Hessian };

// Which Hessian sizes Hessian records (shared/ic_hessian_mesh.h).
enum class IcHessian { Occlusion, Radiometric, Geometric };

// Where the translational gradient comes from: Ward & Heckbert's strata walls, or the hit-point
// triangles of the occlusion mesh.
enum class IcGradient { WardHeckbert, Triangles };

struct IcSettings {
  float accuracy = 0.4f;   // Ward's a: the footprint is a R_i; smaller is more records and less error
  uint32_t rays = 1024;    // gather rays per record, as M x N strata (ic_strata)
  IcMetric metric = IcMetric::Ward;
  uint32_t bounces = 0;    // gather-path bounces (0: the render's max depth - 1)
  bool gradients = true;   // extrapolate with gradients when interpolating
  bool neighbor_clamp = false;  // off by default: on the Cornell box 2.7x the records for 5 % less error
  bool behind_test = true;
  bool normal_limit = true;
  bool gradient_limit = true;
  bool gradient_cap = true;
  bool world_clamp = true;
  bool screen_clamp = true;
  bool cache_direct = false;     // records hold total irradiance; no per-pixel direct pass
  float min_px = 6.0f;             // footprint radius a R_i at least this many pixels
  float max_px = 48.0f;          // and at most this many
  float world_min_fraction = 1.0f / 256.0f;  // R_i >= scene size / 256 (Radiance minarad = S / ar)
  float world_max_fraction = 0.2f;           // R_i <= 0.2 scene size (Radiance maxarad)
  uint32_t coarse_spacing = 0;   // pixels between sites of the first level (0: ~1/16 of the image, a power of 2)
  uint32_t fine_spacing = 1;     // of the last level
  float coverage_threshold = 0;  // a site becomes a record below this weight sum (0: per metric, ward 2, tl 1)
  uint32_t max_records = 1u << 19;
  // Hessian error control (metric Hessian): the one quality knob, and its fix-ups.
  IcHessian hessian = IcHessian::Occlusion;
  float error = 3e-4f;  // eps: R_k = (eps S^2 / |lambda_k|)^(1/4), S the scene size; 3e-4 makes about the
                        // split sphere's a = 0.4 record count on the Cornell box (docs/hessian.md)
  float max_aspect = 2.0f;         // R_v <= max_aspect R_u (Radiance: 2)
  bool second_order = false;       // extrapolate with the Hessian too
  IcGradient gradient = IcGradient::WardHeckbert;
  float hessian_max_angle = 0.35f;  // radians: the tent weight's normal reach (Radiance: 10 deg + a)
  // Record budget: a target count instead of a threshold (0: off). The build searches the knob
  // (eps for the Hessian metric, a otherwise) until the count is within budget_tolerance of it.
  uint32_t target_records = 0;
  float budget_tolerance = 0.05f;
};

// Sets the metric and the defaults that go with it: Hessian records get wider pixel clamps
// ([1.5, 64] px: their radii need no clamping to be sane, Schwarzhaupt et al. 2012), the split
// sphere keeps IcSettings' [6, 48].
void use_metric(IcSettings& s, IcMetric m);
IcMetric parse_metric(const std::string& name);    // ward, tl, hessian; std::invalid_argument otherwise
IcHessian parse_hessian(const std::string& name);  // occlusion, radiometric, geometric

// The kernel's Hessian mesh for these settings (k_ic_hessian_*; none for the split sphere with
// W&H gradients).
uint32_t ic_hessian_mode(const IcSettings& s);
const char* hessian_name(IcHessian h);

// The M x N stratification for about `rays` rays: N = pi M roughly (Radiance: cells about square
// in solid angle), M >= 2, N >= 3, M N <= k_ic_max_strata.
struct IcStrata {
  uint32_t m = 0, n = 0;
};
IcStrata ic_strata(uint32_t rays);

// Throws std::invalid_argument naming the setting for values that make no sense (accuracy not in
// (0, 1], min_px > max_px, rays outside [6, k_ic_max_strata], ...).
void validate(const IcSettings& s);

float coverage_threshold(const IcSettings& s);
uint32_t ic_flags(const IcSettings& s);
const char* metric_name(IcMetric m);

// The push constants every cache kernel gets, for a scene of size `scene_size` (bounding-sphere
// diameter) and a render of `max_depth` bounces.
gpu::IcPush ic_push(const IcSettings& s, float scene_size, uint32_t max_depth);

// The record-budget mode's knob: eps for the Hessian metric, a otherwise; and the push constants
// that depend on it, set for `knob` (the rest of `p` stays).
float budget_knob(const IcSettings& s);
void set_budget_knob(gpu::IcPush& p, const IcSettings& s, float knob, float scene_size);
// The next knob to try for `target` records from the (knob, records) builds so far: log-log
// interpolation between the nearest builds on either side of the target, extrapolation with
// the model exponent (records ~ eps^-1/2 for the Hessian radii, ~ a^-3/2 for the split sphere)
// until the target is bracketed; kept within the knob's valid range.
float next_budget_knob(const IcSettings& s, const std::vector<std::pair<float, uint32_t>>& tried, uint32_t target);

// The coarse-to-fine levels: site spacings from the first level's down to fine_spacing, halving.
std::vector<uint32_t> level_spacings(const IcSettings& s, uint32_t width, uint32_t height);

struct IcLevelStats {
  uint32_t spacing = 0;
  uint32_t candidates = 0;  // surface pixels on the level's grid
  uint32_t records = 0;     // new records made there
};

struct IcStats {
  std::vector<IcLevelStats> levels;
  uint32_t records = 0;
  uint32_t initial_records = 0;  // of those, given by RenderOptions::ic_initial_records
  uint64_t gather_rays = 0;      // rays traced by the records (gather paths and their shadow rays)
  uint32_t fallback_pixels = 0;  // surface pixels no record reached
  uint32_t surface_pixels = 0;
  uint32_t neighbor_clamped = 0;
  bool record_limit_reached = false;
  IcStrata strata;
  // Record-budget mode: the builds tried and the knob (eps or a) of the one kept.
  uint32_t budget_tries = 0;
  float budget_knob = 0.0f;
};

}  // namespace icvk
