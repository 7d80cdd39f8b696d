// slice_budget.h: cuts long GPU work into submissions that fit a time budget (the preview's frame
// budget: input never waits on a long submission, and a camera move cancels between them). Each
// kind of work ("direct", "ic records", "ic splat") sizes its next slice from the last one timed:
// units x budget / time, at most doubled or halved a step. A ratio of time to units would not do:
// a dispatch has a fixed cost (about 12 ms for the record kernel on lavapipe, measured), so small
// slices look dear per unit and the slices would shrink to one unit; the step control instead
// settles where a slice takes the budget, fixed cost included.
#pragma once
#include <cstdint>
#include <map>
#include <string>

namespace icvk {

class SliceBudget {
 public:
  // budget_ms <= 0: no budget; every slice is all the work that is left.
  explicit SliceBudget(double budget_ms = 0.0) : budget_ms_(budget_ms) {}
  bool enabled() const { return budget_ms_ > 0.0; }
  double budget_ms() const { return budget_ms_; }

  // Units of `work` for the next slice, out of `remaining`: a whole number of `granule`s (at least
  // one, the last slice excepted) expected to take about the budget. Work never timed starts with
  // `first_guess` units.
  uint64_t next(const std::string& work, uint64_t remaining, uint64_t granule, uint64_t first_guess) const;
  // A slice of `units` of `work` took `ms` (submission to completion).
  void timed(const std::string& work, uint64_t units, double ms);

  // The units a slice of `work` gets now (0 before its first slice).
  double target_units(const std::string& work) const;
  // The last slice's time, of any work (the panel shows it against the budget).
  double last_ms() const { return last_ms_; }

 private:
  double budget_ms_;
  std::map<std::string, double> target_;
  // Whether the last slice next() gave of a work was cut short by the work left (the rest).
  mutable std::map<std::string, bool> last_was_rest_;
  double last_ms_ = 0.0;
};

}  // namespace icvk
