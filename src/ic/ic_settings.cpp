#include "ic/ic_settings.h"

#include <algorithm>
#include <cmath>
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
  require(finite_positive(s.min_px) && finite_positive(s.max_px) && s.max_px <= 4096.0f,
          "--ic-min-px and --ic-max-px must be positive pixel counts up to 4096");
  require(s.min_px <= s.max_px, "--ic-min-px " + std::to_string(s.min_px) + " is larger than --ic-max-px " +
                                    std::to_string(s.max_px));
  require(s.bounces <= 64, "--bounces " + std::to_string(s.bounces) + " is more than 64");
  require(finite_positive(s.world_min_fraction) && finite_positive(s.world_max_fraction) &&
              s.world_min_fraction <= s.world_max_fraction,
          "world radius fractions must be positive with min <= max");
  require(s.fine_spacing >= 1 && (s.coarse_spacing == 0 || s.coarse_spacing >= s.fine_spacing),
          "the coarse site spacing must be at least the fine one");
  require(s.max_records >= 1, "the record limit must be at least 1");
  require(std::isfinite(s.coverage_threshold) && s.coverage_threshold >= 0.0f, "the coverage threshold must be >= 0");
}

float coverage_threshold(const IcSettings& s) {
  if (s.coverage_threshold > 0.0f) return s.coverage_threshold;
  // Ward's normalized weight is 1 at half the footprint, T&L's 0.5 there: either way, a pixel
  // counts as covered when the records reaching it weigh as much as two records at half their
  // reach. Two rather than one: away from crevices record noise, not interpolation, limits the
  // error, so overlap pays (docs/irradiance-cache.md: at a = 0.4 on the Cornell box, 2.48 % instead
  // of 2.9 % relative RMSE for 12 % more records).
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
  return f;
}

const char* metric_name(IcMetric m) { return m == IcMetric::Ward ? "ward" : "tl"; }

gpu::IcPush ic_push(const IcSettings& s, float scene_size, uint32_t max_depth) {
  gpu::IcPush p{};
  const IcStrata strata = ic_strata(s.rays);
  p.strata_m = strata.m;
  p.strata_n = strata.n;
  p.flags = ic_flags(s);
  p.metric = s.metric == IcMetric::Ward ? gpu::k_ic_metric_ward : gpu::k_ic_metric_tl;
  p.accuracy = s.accuracy;
  p.world_min_radius = s.world_min_fraction * scene_size;
  p.world_max_radius = s.world_max_fraction * scene_size;
  p.min_px = s.min_px;
  p.max_px = s.max_px;
  // Ward's limit: 10 degrees + a radians (Radiance ambient.c).
  p.cos_normal_limit = std::cos(0.17453293f + s.accuracy);
  p.bounces = s.bounces > 0 ? s.bounces : std::max<uint32_t>(1, max_depth) - 1;
  p.direct_scale = 1.0f;
  return p;
}

std::vector<uint32_t> level_spacings(const IcSettings& s, uint32_t width, uint32_t height) {
  uint32_t coarse = s.coarse_spacing;
  if (coarse == 0) {
    coarse = 1;
    while (coarse * 2 <= std::max(width, height) / 16) coarse *= 2;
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
