#include "ic/cache_compat.h"

#include <cstdio>

#include "shared/ic_common.h"

namespace icvk {
namespace {

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

struct FlagName {
  uint32_t bit;
  const char* name;
};
constexpr FlagName k_flag_names[] = {
    {gpu::k_ic_gradients, "gradients"},           {gpu::k_ic_behind_test, "behind-test"},
    {gpu::k_ic_normal_limit, "normal-limit"},     {gpu::k_ic_gradient_limit, "gradient-limit"},
    {gpu::k_ic_gradient_cap, "gradient-cap"},     {gpu::k_ic_world_clamp, "world-clamp"},
    {gpu::k_ic_screen_clamp, "screen-clamp"},     {gpu::k_ic_neighbor_clamp, "neighbor-clamp"},
    {gpu::k_ic_cache_direct, "cache-direct"},     {gpu::k_ic_second_order, "second-order"},
    {gpu::k_ic_triangle_gradient, "triangle-gradient"}, {gpu::k_ic_leak_control, "leak-control"},
};

void compare(std::vector<std::string>& out, const char* what, const std::string& file, const std::string& render) {
  if (file != render) out.push_back(std::string(what) + ": the file's " + file + ", this render's " + render);
}

std::string on_off(uint32_t flags, uint32_t bit) { return (flags & bit) ? "on" : "off"; }

}  // namespace

std::string describe_flags(uint32_t flags) {
  std::string out;
  for (const FlagName& f : k_flag_names)
    if (flags & f.bit) out += (out.empty() ? "" : " ") + std::string(f.name);
  return out.empty() ? "none" : out;
}

CacheCompatibility compare_cache_settings(const CacheFileSettings& f, const CacheFileSettings& r) {
  CacheCompatibility c;
  compare(c.errors, "metric", metric_name(f.metric), metric_name(r.metric));
  compare(c.errors, "gather bounces", std::to_string(f.bounces), std::to_string(r.bounces));
  compare(c.errors, "--ic-cache-direct", on_off(f.flags, gpu::k_ic_cache_direct), on_off(r.flags, gpu::k_ic_cache_direct));
  // The Hessian variant decides what the records' Hessians and axes mean.
  compare(c.errors, "Hessian", std::to_string(f.hessian), std::to_string(r.hessian));
  compare(c.notes, "--ic-accuracy", num(double(f.accuracy)), num(double(r.accuracy)));
  compare(c.notes, "--ic-error", num(double(f.error)), num(double(r.error)));
  compare(c.notes, "--ic-max-aspect", num(double(f.max_aspect)), num(double(r.max_aspect)));
  compare(c.notes, "strata", std::to_string(f.strata_m) + "x" + std::to_string(f.strata_n),
          std::to_string(r.strata_m) + "x" + std::to_string(r.strata_n));
  compare(c.notes, "footprint px", num(double(f.min_px)) + ".." + num(double(f.max_px)),
          num(double(r.min_px)) + ".." + num(double(r.max_px)));
  compare(c.notes, "coverage threshold", num(double(f.coverage_threshold)), num(double(r.coverage_threshold)));
  compare(c.notes, "world radius fractions", num(double(f.world_min_fraction)) + ".." + num(double(f.world_max_fraction)),
          num(double(r.world_min_fraction)) + ".." + num(double(r.world_max_fraction)));
  compare(c.notes, "russian roulette start", std::to_string(f.rr_start_depth), std::to_string(r.rr_start_depth));
  for (const FlagName& flag : k_flag_names)
    if (flag.bit != gpu::k_ic_cache_direct) compare(c.notes, flag.name, on_off(f.flags, flag.bit), on_off(r.flags, flag.bit));
  return c;
}

}  // namespace icvk
