#include "ic/ic_settings.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "shared/ic_common.h"

namespace icvk {

IcStrata ic_strata(uint32_t rays) {
  IcStrata s;
  s.m = std::max<uint32_t>(2, static_cast<uint32_t>(std::lround(std::sqrt(rays / 3.14159265))));
  s.n = std::max<uint32_t>(3, static_cast<uint32_t>(std::lround(double(rays) / s.m)));
  while (s.m * s.n > gpu::k_ic_max_strata) --s.n;
  return s;
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}
bool finite_positive(float v) { return std::isfinite(v) && v > 0.0f; }
}  // namespace

void validate(const IcSettings& s) {
  require(std::isfinite(s.accuracy) && s.accuracy > 0.0f && s.accuracy <= 1.0f,
          "--ic-accuracy " + std::to_string(s.accuracy) + " is not in (0, 1]");
  require(s.rays >= 6 && s.rays <= gpu::k_ic_max_strata,
          "--ic-rays " + std::to_string(s.rays) + " is not in [6, " + std::to_string(gpu::k_ic_max_strata) + "]");
  require(std::isfinite(s.record_error) && s.record_error >= 0.0f && s.record_error < 1.0f,
          "--ic-record-error " + std::to_string(s.record_error) + " is not in [0, 1)");
  require(std::isfinite(s.record_budget) && s.record_budget >= 1.0f && s.record_budget <= 16.0f,
          "--ic-record-budget " + std::to_string(s.record_budget) + " is not in [1, 16]");
  require(finite_positive(s.min_px) && finite_positive(s.max_px) && s.max_px <= 4096.0f,
          "--ic-min-px and --ic-max-px must be positive pixel counts up to 4096");
  require(s.min_px <= s.max_px, "--ic-min-px " + std::to_string(s.min_px) + " is larger than --ic-max-px " +
                                    std::to_string(s.max_px));
  require(std::isfinite(s.rc_min_view_cos) && s.rc_min_view_cos >= 0.0f && s.rc_min_view_cos < 1.0f,
          "--rc-min-view-cos " + std::to_string(s.rc_min_view_cos) + " is not in [0, 1)");
  require(s.bounces <= 64, "--bounces " + std::to_string(s.bounces) + " is more than 64");
  require(finite_positive(s.world_min_fraction) && finite_positive(s.world_max_fraction) &&
              s.world_min_fraction <= s.world_max_fraction,
          "world radius fractions must be positive with min <= max");
  require(s.fine_spacing >= 1 && (s.coarse_spacing == 0 || s.coarse_spacing >= s.fine_spacing),
          "the coarse site spacing must be at least the fine one");
  require(s.max_records >= 1, "the record limit must be at least 1");
  require(std::isfinite(s.coverage_threshold) && s.coverage_threshold >= 0.0f, "the coverage threshold must be >= 0");
  require(finite_positive(s.error) && s.error <= 1.0f, "--ic-error " + std::to_string(s.error) + " is not in (0, 1]");
  require(std::isfinite(s.max_aspect) && s.max_aspect >= 1.0f && s.max_aspect <= 64.0f,
          "--ic-max-aspect " + std::to_string(s.max_aspect) + " is not in [1, 64]");
  require(finite_positive(s.hessian_max_angle) && s.hessian_max_angle <= 1.5707964f,
          "the Hessian records' normal reach must be in (0, pi/2] radians");
  require(s.target_records == 0 || s.target_records <= s.max_records,
          "--ic-records " + std::to_string(s.target_records) + " is more than --ic-max-records " +
              std::to_string(s.max_records));
  require(std::isfinite(s.budget_tolerance) && s.budget_tolerance > 0.0f && s.budget_tolerance < 1.0f,
          "the record budget's tolerance must be in (0, 1)");
  require(!s.second_order || s.metric == IcMetric::Hessian, "--second-order needs --ic-metric hessian (the Hessian)");
  require(!s.second_order || s.gradients, "--second-order extrapolates with the gradients: it cannot go with --no-gradients");
  // The triangle gradient is the occlusion mesh's; the other Hessians' patches are no surface.
  require(s.gradient != IcGradient::Triangles || s.metric != IcMetric::Hessian || s.hessian == IcHessian::Occlusion,
          "--ic-gradient triangles needs the occlusion Hessian (--hessian occlusion) or a split-sphere metric");
}

void use_metric(IcSettings& s, IcMetric m) {
  s.metric = m;
  const IcSettings defaults;
  if (m == IcMetric::Hessian) {
    s.min_px = 1.5f;
    s.max_px = 64.0f;
  } else {
    s.min_px = defaults.min_px;
    s.max_px = defaults.max_px;
  }
}

IcMetric parse_metric(const std::string& name) {
  if (const std::optional<IcMetric> m = ic_enum_from_name<IcMetric>(name)) return *m;
  throw std::invalid_argument("unknown cache metric '" + name + "' (ward, tl or hessian)");
}

IcHessian parse_hessian(const std::string& name) {
  if (const std::optional<IcHessian> h = ic_enum_from_name<IcHessian>(name)) return *h;
  throw std::invalid_argument("unknown Hessian '" + name + "' (occlusion, radiometric or geometric)");
}

uint32_t ic_hessian_mode(const IcSettings& s) {
  if (s.metric == IcMetric::Hessian) {
    switch (s.hessian) {
      case IcHessian::Occlusion: return gpu::k_ic_hessian_occlusion;
      case IcHessian::Radiometric: return gpu::k_ic_hessian_radiometric;
      case IcHessian::Geometric: return gpu::k_ic_hessian_geometric;
    }
  }
  // Split-sphere records with triangle gradients need the occlusion mesh.
  return s.gradient == IcGradient::Triangles ? gpu::k_ic_hessian_occlusion : gpu::k_ic_hessian_none;
}

const char* hessian_name(IcHessian h) { return ic_enum_name(h); }

float coverage_threshold(const IcSettings& s) {
  if (s.coverage_threshold > 0.0f) return s.coverage_threshold;
  // Ward's normalized weight is 1 at half the footprint, T&L's 0.5 there: either way, a pixel
  // counts as covered when the records reaching it weigh as much as two records at half their
  // reach. Two rather than one: away from crevices record noise, not interpolation, limits the
  // error, so overlap pays (docs/irradiance-cache.md: at a = 0.4 on the Cornell box, 2.48 % instead
  // of 2.9 % relative RMSE for 12 % more records).
  // The Hessian metric's tent weights are 1 at the record and fall linearly to 0 at its ellipse.
  return s.metric == IcMetric::Ward ? 2.0f : 1.0f;
}

uint32_t ic_flags(const IcSettings& s) {
  uint32_t f = 0;
  if (s.gradients) f |= gpu::k_ic_gradients;
  if (s.behind_test) f |= gpu::k_ic_behind_test;
  if (s.normal_limit) f |= gpu::k_ic_normal_limit;
  if (s.gradient_limit) f |= gpu::k_ic_gradient_limit;
  if (s.gradient_cap) f |= gpu::k_ic_gradient_cap;
  if (s.world_clamp) f |= gpu::k_ic_world_clamp;
  if (s.screen_clamp) f |= gpu::k_ic_screen_clamp;
  if (s.neighbor_clamp) f |= gpu::k_ic_neighbor_clamp;
  if (s.cache_direct) f |= gpu::k_ic_cache_direct;
  if (s.second_order) f |= gpu::k_ic_second_order;
  if (s.gradient == IcGradient::Triangles) f |= gpu::k_ic_triangle_gradient;
  if (s.leak_control) f |= gpu::k_ic_leak_control;
  if (s.light_strata) f |= gpu::k_ic_light_strata;
  return f;
}

const char* metric_name(IcMetric m) { return ic_enum_name(m); }

std::map<std::string, std::string> ic_attributes(const IcSettings& s) {
  std::map<std::string, std::string> a;
  for_each_ic_output(s, k_ic_out_attr, [&](const char* name, auto v) { a[std::string("icvk.ic.") + name] = ic_attribute_text(v); });
  // From the settings: a render that only reuses records (--ic-reuse-only) builds none to report them.
  const IcStrata strata = ic_strata(s.rays);
  a["icvk.ic.rays"] = std::to_string(strata.m) + "x" + std::to_string(strata.n);
  a["icvk.ic.screen_px"] = std::to_string(s.min_px) + ".." + std::to_string(s.max_px);
  return a;
}

IcSettings ic_settings_from(const IcSettingsInput& in) {
  IcSettings s;
  // The metric first: it sets the pixel clamps that go with it, which --ic-min-px/--ic-max-px override.
  if (in.metric) use_metric(s, *in.metric);
#define ICVK_IC_APPLY(type, member, ...) \
  if (in.member) s.member = *in.member;
  ICVK_IC_SETTINGS_FIELDS(ICVK_IC_APPLY)
#undef ICVK_IC_APPLY
  if (s.metric != IcMetric::Hessian && (in.hessian || in.error || in.max_aspect))
    throw std::invalid_argument("--hessian, --ic-error and --ic-max-aspect need --ic-metric hessian");
  validate(s);
  return s;
}

bool same_record_settings(const IcSettings& a, const IcSettings& b) {
  bool same = true;
#define ICVK_IC_SAME(type, member, value, cli, help, cli_max, out, records) \
  if (records) same = same && a.member == b.member;
  ICVK_IC_SETTINGS_FIELDS(ICVK_IC_SAME)
#undef ICVK_IC_SAME
  return same;
}

IcSettings ic_reported_settings(const IcSettings& s, const IcStats& stats) {
  IcSettings t = s;
  if (stats.budget_tries) (s.metric == IcMetric::Hessian ? t.error : t.accuracy) = stats.budget_knob;
  return t;
}

gpu::IcPush ic_push(const IcSettings& s, float scene_size, uint32_t max_depth) {
  gpu::IcPush p{};
  const IcStrata strata = ic_strata(s.rays);
  p.strata_m = strata.m;
  p.strata_n = strata.n;
  p.flags = ic_flags(s);
  p.metric = s.metric == IcMetric::Ward ? gpu::k_ic_metric_ward
             : s.metric == IcMetric::TabellionLamorlette ? gpu::k_ic_metric_tl
                                                         : gpu::k_ic_metric_hessian;
  p.accuracy = s.accuracy;
  p.world_min_radius = s.world_min_fraction * scene_size;
  p.world_max_radius = s.world_max_fraction * scene_size;
  p.min_px = s.min_px;
  p.max_px = s.max_px;
  // Ward's limit: 10 degrees + a radians (Radiance ambient.c).
  p.cos_normal_limit = std::cos(0.17453293f + s.accuracy);
  p.bounces = s.bounces > 0 ? s.bounces : std::max<uint32_t>(1, max_depth) - 1;
  p.direct_scale = 1.0f;
  p.hessian = ic_hessian_mode(s);
  // Escaped gather rays end on a sphere this far away: far enough that its derivatives vanish
  // beside any surface in the scene, near enough for float (ic_hessian_mesh.h).
  p.far_distance = 16.0f * scene_size;
  p.max_aspect = s.max_aspect;
  p.record_error = s.record_error;
  p.record_budget = s.record_budget;
  if (s.metric == IcMetric::Hessian) {
    // The Hessian radii are the footprint (a = 1): eps is the one knob, and the screen clamps
    // bound the footprint in pixels as they are.
    p.accuracy = 1.0f;
    p.error = s.error * scene_size * scene_size;
    p.cos_normal_limit = std::cos(s.hessian_max_angle);
  }
  return p;
}

float budget_knob(const IcSettings& s) { return s.metric == IcMetric::Hessian ? s.error : s.accuracy; }

void set_budget_knob(gpu::IcPush& p, const IcSettings& s, float knob, float scene_size) {
  IcSettings t = s;
  (s.metric == IcMetric::Hessian ? t.error : t.accuracy) = knob;
  const gpu::IcPush q = ic_push(t, scene_size, 1);
  p.accuracy = q.accuracy;
  p.error = q.error;
  p.cos_normal_limit = q.cos_normal_limit;
}

float next_budget_knob(const IcSettings& s, const std::vector<std::pair<float, uint32_t>>& tried, uint32_t target) {
  const bool hessian = s.metric == IcMetric::Hessian;
  // d log(records) / d log(knob) of the model; the measured slope replaces it once two builds bracket the target.
  const double model_slope = hessian ? -0.5 : -1.5;
  const double lo = hessian ? 1e-12 : 0.01, hi = 1.0;
  auto clamp_knob = [&](double k) { return float(std::clamp(k, lo, hi)); };
  if (tried.empty()) return budget_knob(s);
  const double lt = std::log(double(target));
  auto lr = [](uint32_t r) { return std::log(double(std::max<uint32_t>(r, 1))); };
  // Nearest build below and above the target.
  const std::pair<float, uint32_t>* below = nullptr;
  const std::pair<float, uint32_t>* above = nullptr;
  for (const auto& t : tried) {
    if (t.second < target && (!below || t.second > below->second)) below = &t;
    if (t.second >= target && (!above || t.second < above->second)) above = &t;
  }
  if (below && above && below->first != above->first) {
    const double k0 = std::log(double(below->first)), k1 = std::log(double(above->first));
    const double r0 = lr(below->second), r1 = lr(above->second);
    // Interpolate in log-log, but stay strictly inside the bracket (a tenth from either end at
    // worst) so that a step in the count cannot stall the search.
    double f = r1 > r0 ? (lt - r0) / (r1 - r0) : 0.5;
    f = std::clamp(f, 0.1, 0.9);
    return clamp_knob(std::exp(k0 + f * (k1 - k0)));
  }
  // Not bracketed yet: step along the slope of the last two builds (the clamps flatten the model's
  // near the ends), or the model's with one build. Towards more records the Hessian search aims a
  // little short (0.85 of the target) while it is far below, since records it overshoots by are
  // traced for nothing.
  const auto& last = tried.back();
  double slope = model_slope;
  if (tried.size() >= 2) {
    const auto& prev = tried[tried.size() - 2];
    const double dk = std::log(double(last.first)) - std::log(double(prev.first));
    // Never flatter than 0.7 of the model's: a flat stretch (where the clamps hold the radii)
    // would otherwise send the next try far past the target.
    if (dk != 0.0) slope = std::clamp((lr(last.second) - lr(prev.second)) / dk, -4.0, 0.7 * model_slope);
  }
  const bool far_below = hessian && double(last.second) < 0.85 * double(target);
  const double aim = far_below ? std::log(0.85 * double(target)) : lt;
  return clamp_knob(double(last.first) * std::exp((aim - lr(last.second)) / slope));
}

std::vector<uint32_t> level_spacings(const IcSettings& s, uint32_t width, uint32_t height) {
  uint32_t coarse = s.coarse_spacing;
  if (coarse == 0) {
    // The first level's grid gets a record at every site: ~1/16 of the image for the split sphere;
    // Hessian records, whose radii span more than an order of magnitude, start from ~1/4 and let
    // the Hessian decide where the next levels add (a 16-pixel grid alone would spend 256 records
    // of a 256 x 256 image uniformly).
    const uint32_t fraction = s.metric == IcMetric::Hessian ? 4u : 16u;
    coarse = 1;
    while (coarse * 2 <= std::max(width, height) / fraction) coarse *= 2;
  }
  coarse = std::max(coarse, s.fine_spacing);
  std::vector<uint32_t> out;
  for (uint32_t sp = coarse;; sp /= 2) {
    if (sp <= s.fine_spacing) {
      out.push_back(s.fine_spacing);
      break;
    }
    out.push_back(sp);
  }
  return out;
}

}  // namespace icvk
