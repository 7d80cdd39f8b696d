#pragma once
// Per-run table of GPU time per named pass, filled from timestamp queries.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace icvk::vk {

struct PassTiming {
  std::string name;
  double total_ms = 0;  // summed over every execution of the pass
  uint32_t count = 0;   // executions
};

class TimingTable {
 public:
  void add(std::string_view pass, double ms);
  const std::vector<PassTiming>& rows() const { return rows_; }  // in first-seen order
  const PassTiming* find(std::string_view pass) const;
  double total_ms() const;
  // GPU idle time inside batches: the gaps between one pass's end and the next one's start.
  void add_idle(double ms) { idle_ms_ += ms; }
  double idle_ms() const { return idle_ms_; }
  // A fixed-width table: pass, total ms, count, ms per execution.
  std::string format() const;

 private:
  std::vector<PassTiming> rows_;
  double idle_ms_ = 0.0;
};

}  // namespace icvk::vk
