// ic_settings_fields.h: the one list of the irradiance cache's settings (IcSettings). Each field
// is written here once; IcSettings is declared from it, and the `--ic-*` options, the EXR
// attributes, the `--stats-json` object, and which settings make records reusable
// (same_record_settings) iterate it. The X-macro style of shaders/shared/types.h.
//
// F(type, member, default, cli, help, cli_max, out, records)
//   type     float, uint32_t, bool, or an enum with a name table (ic_enum_names)
//   cli      the option's CLI11 spelling, or nullptr for a setting with no option. A bool's flag
//            turns the field on, except a lone "--no-..." flag, which turns it off; "!--no-x"
//            after a comma is CLI11's negation.
//   help     the option's help text
//   cli_max  uint options: the option accepts [1, cli_max] (0: no range check)
//   out      k_ic_out_* bits: written as the EXR attribute icvk.ic.<member> and/or the stats JSON
//            key ic.<member>, always or only with the Hessian metric
//   records  whether the field changes which records are made or what they hold (false: it
//            changes only the interpolation), so records made with another value are not reused
//
// Fields that are not plain values keep small explicit hooks where they are written: `rays` is
// stated as the M x N strata traced, min_px/max_px as one "min..max" footprint, and the
// record-budget search's knob (accuracy or error) as the value it found (ic_reported_settings).
//
// The list's order is the `--ic-*` options' order in `icvk render --help`.
#pragma once
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace icvk {

enum class IcMetric { Ward, TabellionLamorlette, Hessian };

// Which Hessian sizes Hessian records (shared/ic_hessian_mesh.h).
enum class IcHessian { Occlusion, Radiometric, Geometric };

// Where the translational gradient comes from: Ward & Heckbert's strata walls, or the hit-point
// triangles of the occlusion mesh.
enum class IcGradient { WardHeckbert, Triangles };

// Each enum's names, indexed by its value: how the options spell them and how they are written.
inline constexpr const char* k_ic_metric_names[] = {"ward", "tl", "hessian"};
inline constexpr const char* k_ic_hessian_names[] = {"occlusion", "radiometric", "geometric"};
inline constexpr const char* k_ic_gradient_names[] = {"wh", "triangles"};
inline std::span<const char* const> ic_enum_names(IcMetric) { return k_ic_metric_names; }
inline std::span<const char* const> ic_enum_names(IcHessian) { return k_ic_hessian_names; }
inline std::span<const char* const> ic_enum_names(IcGradient) { return k_ic_gradient_names; }

template <class E>
const char* ic_enum_name(E e) {
  const std::span<const char* const> names = ic_enum_names(e);
  const size_t i = static_cast<size_t>(e);
  return i < names.size() ? names[i] : "?";
}
// The value named `name`, or nullopt.
template <class E>
std::optional<E> ic_enum_from_name(const std::string& name) {
  const std::span<const char* const> names = ic_enum_names(E{});
  for (size_t i = 0; i < names.size(); ++i)
    if (name == names[i]) return static_cast<E>(i);
  return std::nullopt;
}

// Where a field is written (the list's `out`).
inline constexpr unsigned k_ic_out_attr = 1u;     // EXR attribute icvk.ic.<member>
inline constexpr unsigned k_ic_out_json = 2u;     // --stats-json ic.<member>
inline constexpr unsigned k_ic_out_hessian = 4u;  // only with --ic-metric hessian

// clang-format off
#define ICVK_IC_SETTINGS_FIELDS(F)                                                                                     \
  /* Ward's a: the footprint is a R_i; smaller is more records and less error */                                       \
  F(float, accuracy, 0.4f, "--ic-accuracy", "Error threshold a in (0, 1]: smaller means more records; default 0.4",    \
    0, ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                            \
  /* gather rays per record, as M x N strata (ic_strata); written as the strata */                                     \
  F(uint32_t, rays, 1024, "--ic-rays", "Gather rays per record (M x N strata); default 1024", 0, 0, true)              \
  /* adaptive super-sampling of the gather (shaders/shared/ic_refine.h): the relative standard */                      \
  /* error each record aims at (0: off), and its bound in gather samples per stratum on average */                     \
  F(float, record_error, 0.0f, "--ic-record-error",                                                                    \
    "Records super-sample their noisiest strata until their relative standard error is at most this (0: off); "        \
    "default 0",                                                                                                       \
    0, ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                            \
  F(float, record_budget, 4.0f, "--ic-record-budget",                                                                  \
    "With --ic-record-error: at most this many gather samples per stratum on average, in [1, 16]; default 4", 0,       \
    ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                               \
  /* given on the command line, it also sets the pixel clamps that go with it (use_metric) */                          \
  F(::icvk::IcMetric, metric, ::icvk::IcMetric::Ward, "--ic-metric",                                                   \
    "ward (split sphere), tl (Tabellion-Lamorlette) or hessian (Hessian radii, elliptical records); default ward", 0,  \
    ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                               \
  F(::icvk::IcHessian, hessian, ::icvk::IcHessian::Occlusion, "--hessian",                                             \
    "With --ic-metric hessian: occlusion (hit-point triangles), radiometric (occlusion-unaware) or "                   \
    "geometric (unit radiance); default occlusion",                                                                    \
    0, ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json | ::icvk::k_ic_out_hessian, true)                                 \
  /* eps: R_k = (eps S^2 / |lambda_k|)^(1/4), S the scene size; 3e-4 makes about the split sphere's */                 \
  /* a = 0.4 record count on the Cornell box (docs/hessian.md) */                                                      \
  F(float, error, 3e-4f, "--ic-error",                                                                                 \
    "Hessian metric's error threshold eps in (0, 1]: R = (eps S^2 / |lambda|)^(1/4); default 3e-4", 0,                 \
    ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json | ::icvk::k_ic_out_hessian, true)                                    \
  /* Record budget: a target count instead of a threshold (0: off). The build searches the knob */                     \
  /* (eps for the Hessian metric, a otherwise) until the count is within budget_tolerance of it. */                    \
  F(uint32_t, target_records, 0, "--ic-records",                                                                       \
    "Record budget: search the threshold (eps, or a) for this many records, +-5 %", 1u << 24, 0, true)                 \
  /* R_v <= max_aspect R_u (Radiance: 2) */                                                                            \
  F(float, max_aspect, 2.0f, "--ic-max-aspect", "Hessian records' largest ratio of their radii; default 2", 0, 0, true) \
  F(::icvk::IcGradient, gradient, ::icvk::IcGradient::WardHeckbert, "--ic-gradient",                                   \
    "Translational gradient: wh (Ward-Heckbert) or triangles (hit-point mesh)", 0, ::icvk::k_ic_out_json, true)        \
  /* extrapolate with the Hessian too */                                                                               \
  F(bool, second_order, false, "--second-order", "Extrapolate with the Hessian too (needs --ic-metric hessian)", 0,    \
    ::icvk::k_ic_out_json | ::icvk::k_ic_out_hessian, false)                                                           \
  /* extrapolate with gradients when interpolating */                                                                  \
  F(bool, gradients, true, "--no-gradients", "Interpolate without the irradiance gradients", 0,                        \
    ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, false)                                                              \
  /* footprint radius a R_i at least this many pixels, and at most (written as one "min..max") */                      \
  F(float, min_px, 6.0f, "--ic-min-px", "Smallest record footprint radius in pixels; default 6 (hessian: 1.5)", 0, 0,  \
    true)                                                                                                              \
  F(float, max_px, 48.0f, "--ic-max-px", "Largest record footprint radius in pixels; default 48 (hessian: 64)", 0, 0,  \
    true)                                                                                                              \
  /* a site becomes a record below this weight sum (0: per metric, ward 2, tl 1; coverage_threshold()) */              \
  F(float, coverage_threshold, 0.0f, "--ic-coverage",                                                                  \
    "Weight sum below which a site gets a record (ward: 2 = two records at half their reach; default per metric)", 0,  \
    0, true)                                                                                                           \
  /* off by default: on the Cornell box 2.7x the records for 5 % less error */                                         \
  F(bool, neighbor_clamp, false, "--neighbor-clamp,!--no-neighbor-clamp",                                              \
    "Clamp radii by their neighbours' (R_i <= R_j + |x_i - x_j|); default off", 0, 0, true)                            \
  /* gather-path bounces (0: the render's max depth - 1) */                                                            \
  F(uint32_t, bounces, 0, "--bounces", "Bounces of the gather paths (1 = one bounce); default: --max-depth - 1", 64,   \
    0, true)                                                                                                           \
  F(uint32_t, max_records, 1u << 19, "--ic-max-records", "Stop adding records past this many; default 524288",         \
    1u << 24, 0, true)                                                                                                 \
  /* records hold total irradiance; no per-pixel direct pass */                                                        \
  /* scenes with media: the march computes the emissive triangles' single scattering per pixel */                    \
  /* (equiangular light samples) and the volume records hold multiple scattering only; off, the */                    \
  /* records hold both, measured better at equal time (docs/media.md, "Single scattering") */                          \
  F(bool, volume_direct_single, false, "--volume-direct-single",                                                      \
    "Scenes with media: single scattering of the lamps per pixel, the volume records multiple scattering only", 0,    \
    ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                               \
  F(bool, cache_direct, false, "--ic-cache-direct", "Records hold direct light too (no per-pixel direct pass)", 0, 0,  \
    true)                                                                                                              \
  /* glossy surfaces: radiance records (hemispherical harmonics, docs/radiance-cache.md), or off: */                    \
  /* the BSDF's non-Lambertian rest path-traced per pixel */                                                           \
  F(bool, radiance_cache, true, "--no-radiance-cache",                                                                 \
    "Glossy surfaces: path-trace the BSDF's non-Lambertian rest instead of caching radiance records", 0,              \
    ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                               \
  /* the radiance records' order (0: per material, the lowest within 2 % on a 20-degree cap of light) */                \
  F(uint32_t, rc_order, 0, "--rc-order",                                                                               \
    "Radiance records' hemispherical-harmonic order, 1..10, for every glossy material; default: per material from "   \
    "its lobe (docs/radiance-cache.md)",                                                                               \
    10, ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                           \
  /* radiance records serve a glossy pixel only where its view's cos theta_o is at least this (0: */                   \
  /* every view); below it the direct pass path-traces the rest (docs/radiance-cache.md, "Grazing views") */           \
  F(float, rc_min_view_cos, 0.0f, "--rc-min-view-cos",                                                                 \
    "Radiance records serve glossy pixels seen at cos theta_o >= this, in [0, 1); the rest are path-traced; default 0 " \
    "(every view)",                                                                                                    \
    0, ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, false)                                                           \
  /* no weight behind an obstacle the record's low gather rays hit (shaders/shared/ic_horizon.h) */                    \
  F(bool, leak_control, true, "--leak-control,!--no-leak-control",                                                     \
    "Leak control: records get no weight behind what their low gather rays hit; default on", 0,                        \
    ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                               \
  /* the gather's first light samples stratified across the record's strata (shared/ic_gather.h); off */              \
  /* by default: on the Cornell box within the bench's noise (docs/irradiance-cache.md) */                             \
  F(bool, light_strata, false, "--light-strata,!--no-light-strata",                                                    \
    "Stratify the gather paths' first light samples across each record's strata; default off", 0,                     \
    ::icvk::k_ic_out_attr | ::icvk::k_ic_out_json, true)                                                               \
  F(bool, behind_test, true, "--no-behind-test", "Fix-up switch: no behind test", 0, 0, true)                          \
  F(bool, normal_limit, true, "--no-normal-limit", "Fix-up switch: no normal-angle limit", 0, 0, true)                 \
  F(bool, gradient_limit, true, "--no-gradient-limit", "Fix-up switch: no R <= E/|grad E| limit", 0, 0, true)          \
  F(bool, gradient_cap, true, "--no-gradient-cap", "Fix-up switch: no cap on the gradient's change", 0, 0, true)       \
  F(bool, world_clamp, true, "--no-world-clamp", "Fix-up switch: no world-space radius limits", 0, 0, true)            \
  F(bool, screen_clamp, true, "--no-screen-clamp", "Fix-up switch: no screen-space radius limits", 0, 0, true)         \
  /* R_i >= scene size / 256 (Radiance minarad = S / ar), R_i <= 0.2 scene size (Radiance maxarad) */                  \
  F(float, world_min_fraction, 1.0f / 256.0f, nullptr, "", 0, 0, true)                                                 \
  F(float, world_max_fraction, 0.2f, nullptr, "", 0, 0, true)                                                          \
  /* pixels between sites of the first level (0: ~1/16 of the image, a power of 2), and of the last */                 \
  F(uint32_t, coarse_spacing, 0, nullptr, "", 0, 0, true)                                                              \
  F(uint32_t, fine_spacing, 1, nullptr, "", 0, 0, true)                                                                \
  /* radians: the Hessian tent weight's normal reach (Radiance: 10 deg + a) */                                         \
  F(float, hessian_max_angle, 0.35f, nullptr, "", 0, 0, true)                                                          \
  /* the record budget's tolerance: the search stops within this fraction of target_records */                         \
  F(float, budget_tolerance, 0.05f, nullptr, "", 0, 0, true)
// clang-format on

// One optional value per field: what a command line asked for (unset: the default, or the
// metric's default). ic_settings_from(input) makes the IcSettings.
#define ICVK_IC_INPUT_FIELD(type, member, ...) std::optional<type> member;
struct IcSettingsInput {
  ICVK_IC_SETTINGS_FIELDS(ICVK_IC_INPUT_FIELD)
};
#undef ICVK_IC_INPUT_FIELD

// Generic per-type helpers: a field's value as an EXR attribute string ("on"/"off" for bools,
// names for enums, std::to_string otherwise).
inline std::string ic_attribute_text(float v) { return std::to_string(v); }
inline std::string ic_attribute_text(uint32_t v) { return std::to_string(v); }
inline std::string ic_attribute_text(bool v) { return v ? "on" : "off"; }
template <class E>
  requires std::is_enum_v<E>
std::string ic_attribute_text(E v) {
  return ic_enum_name(v);
}

}  // namespace icvk
