// progress.h: progress reporting for long work. On a terminal, one bar redrawn in place
// ("[#####     ] 48/128 spp  3.1 Mrays/s  ETA 12 s"); when stderr is not a terminal, a plain line
// at most every few seconds, so CI logs stay short. Quiet mode prints nothing.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace icvk {

class Progress {
 public:
  // `unit` names what is counted ("spp", "records"). total must be > 0.
  Progress(std::string label, uint64_t total, std::string unit, bool quiet);
  ~Progress();  // finishes the line if finish() was not called
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` of `total` are finished; `rate_text` is shown beside it (e.g. "3.1 Mrays/s").
  void update(uint64_t done, const std::string& rate_text = {});
  void finish();

 private:
  std::string label_, unit_;
  uint64_t total_;
  bool quiet_, tty_, finished_ = false;
  std::chrono::steady_clock::time_point start_, last_print_;
};

}  // namespace icvk
