#include "util/slice_budget.h"

#include <algorithm>
#include <cmath>

namespace icvk {

namespace {
constexpr double k_max_step = 2.0;  // a slice grows or shrinks by at most this factor a step
}

uint64_t SliceBudget::next(const std::string& work, uint64_t remaining, uint64_t granule, uint64_t first_guess) const {
  if (remaining == 0) return 0;
  if (!enabled()) return remaining;
  granule = std::max<uint64_t>(granule, 1);
  const double target = target_units(work);
  double units = target > 0.0 ? target : static_cast<double>(first_guess);
  units = std::floor(units / static_cast<double>(granule)) * static_cast<double>(granule);
  const bool rest = units >= static_cast<double>(remaining);
  const uint64_t whole = rest ? remaining : static_cast<uint64_t>(units);
  last_was_rest_[work] = rest;
  return std::clamp<uint64_t>(whole, std::min(granule, remaining), remaining);
}

void SliceBudget::timed(const std::string& work, uint64_t units, double ms) {
  if (units == 0 || !(ms >= 0.0) || !std::isfinite(ms)) return;
  last_ms_ = ms;
  const double step = std::clamp(budget_ms_ / std::max(ms, 1e-3), 1.0 / k_max_step, k_max_step);
  auto [it, fresh] = target_.try_emplace(work, static_cast<double>(units) * step);
  if (fresh) return;
  // A slice cut short by the work left says something only when it overran the budget.
  const auto rest = last_was_rest_.find(work);
  if (rest == last_was_rest_.end() || !rest->second) it->second = static_cast<double>(units) * step;
  else if (ms > budget_ms_) it->second *= step;
}

double SliceBudget::target_units(const std::string& work) const {
  const auto it = target_.find(work);
  return it == target_.end() ? 0.0 : it->second;
}

}  // namespace icvk
