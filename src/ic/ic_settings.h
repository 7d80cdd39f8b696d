// ic_settings.h: what an irradiance-cache render is asked for (the `--ic-*` options), with the
// defaults of REFERENCE.md e.6 tuned on the Cornell box (docs/irradiance-cache.md), and what the
// build reports.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ic/ic_settings_fields.h"
#include "shared/types.h"

namespace icvk {

// The settings, declared from their field list (ic_settings_fields.h: defaults, options, where
// each is written).
#define ICVK_IC_SETTINGS_DECLARE(type, member, value, ...) type member = value;
struct IcSettings {
  ICVK_IC_SETTINGS_FIELDS(ICVK_IC_SETTINGS_DECLARE)
};
#undef ICVK_IC_SETTINGS_DECLARE

// Calls visit(name, value) for each field the list writes to `where` (k_ic_out_attr or
// k_ic_out_json), in the list's order; Hessian-only ones only with the Hessian metric.
template <class Visit>
void for_each_ic_output(const IcSettings& s, unsigned where, Visit&& visit) {
#define ICVK_IC_OUTPUT(type, member, value, cli, help, cli_max, out, records)                                          \
  if (((out) & where) && (!((out) & k_ic_out_hessian) || s.metric == IcMetric::Hessian))                               \
    visit(#member, s.member);
  ICVK_IC_SETTINGS_FIELDS(ICVK_IC_OUTPUT)
#undef ICVK_IC_OUTPUT
}

// The settings as EXR attributes ("icvk.ic.<member>": the list's k_ic_out_attr fields, and "rays"
// as the M x N strata, "screen_px" as "min..max"); `s` as ic_reported_settings states them.
std::map<std::string, std::string> ic_attributes(const IcSettings& s);

// The settings a command line asked for: the metric first (use_metric: its pixel clamps), then
// every other field given. Throws std::invalid_argument for Hessian-only options without the
// Hessian metric, and whatever validate() throws.
IcSettings ic_settings_from(const IcSettingsInput& in);

// Whether records made with `a` may serve a render with `b`: every field the list marks as
// shaping the records is equal (the camera and path depths are the caller's).
bool same_record_settings(const IcSettings& a, const IcSettings& b);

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
  uint32_t spacing = 0;     // pixels; volume records: per mille of the media's size S
  uint32_t candidates = 0;  // surface pixels on the level's grid
  uint32_t records = 0;     // new records made there
};

// What the build reports. The plain counters are a field list too: F(type, member), each written
// as the stats JSON key ic.<member> (--stats prints them in sentences).
#define ICVK_IC_STATS_FIELDS(F)                                                                                        \
  F(uint32_t, records)                                                                                                 \
  F(uint32_t, initial_records)  /* of those, given by RenderOptions::ic_initial_records */                             \
  F(uint64_t, gather_rays)      /* rays traced by the records (gather paths and their shadow rays) */                  \
  F(uint32_t, fallback_pixels)  /* surface pixels no record reached */                                                 \
  F(uint32_t, surface_pixels)                                                                                          \
  F(uint32_t, neighbor_clamped)                                                                                        \
  /* radiance records (glossy scenes, docs/radiance-cache.md) */                                                       \
  F(uint32_t, rc_order)            /* the records' order (0: no radiance records) */                                   \
  F(uint32_t, rc_pixels)           /* glossy pixels the radiance records serve */                                      \
  F(uint32_t, rc_fallback_pixels)  /* ... of those, no record had weight: the nearest record's light, or with none */  \
                                   /* in the tile the Lambertian part alone */                                         \
  F(uint32_t, rc_cut_pixels)       /* ... of those, lavapipe's loop budget left some weighted records out */         \
  F(uint32_t, rc_traced_pixels)    /* glossy pixels whose non-Lambertian rest is path-traced per pixel */              \
  F(uint32_t, rc_grazing_pixels)   /* ... of those, the records' material seen at a grazing angle (rc_serves_view) */  \
  F(uint64_t, rc_coefficient_bytes) /* the records' coefficients */                                                    \
  F(uint64_t, rc_table_bytes)      /* the BSDF tables and the tilt matrices on the device */            \
  /* volumetric radiance records (scenes with media, docs/media.md) */                                                 \
  F(uint32_t, volume_records)                                                                                          \
  F(uint32_t, volume_samples)       /* light and direction samples per record */                                       \
  F(uint64_t, volume_record_bytes)  /* the records on the device */                                                    \
  F(uint64_t, volume_lookup_bytes)  /* their world-space lookup grid */                                                \
  F(float, volume_missed)           /* the mean fraction of a pixel's march steps no record reached */

#define ICVK_IC_STATS_DECLARE(type, member) type member = 0;
struct IcStats {
  std::vector<IcLevelStats> levels;
  ICVK_IC_STATS_FIELDS(ICVK_IC_STATS_DECLARE)
  bool record_limit_reached = false;
  IcStrata strata;
  // Record-budget mode: the builds tried and the knob (eps or a) of the one kept.
  uint32_t budget_tries = 0;
  float budget_knob = 0.0f;
};
#undef ICVK_IC_STATS_DECLARE

// The settings as a render states them (EXR attributes, stats JSON): with a record budget, the
// knob the search found (eps for the Hessian metric, a otherwise) in place of the asked one.
IcSettings ic_reported_settings(const IcSettings& s, const IcStats& stats);

}  // namespace icvk
