// progress.h: progress reporting for long work. On a terminal, one bar redrawn in place
// ("render [#######-------------]  48/128 spp  3.1 Mrays/s  ETA 0:12"); when stderr is not a terminal, a plain line
// at most every few seconds, so CI logs stay short. Quiet mode prints nothing.
//
// Details: everything goes to stderr. The first update() prints at once; later ones at most every
// 0.1 s on a terminal ('\r' redraw) and every 5 s otherwise (one line each). finish() prints the
// final state with the elapsed time ("done in 0:12", or "stopped after" when done < total) and a
// newline. ICVK_PROGRESS=tty|plain|off overrides the terminal detection (isatty(STDERR_FILENO)) for
// tests and CI; other values are ignored, and `quiet` always wins. Not thread-safe.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace icvk {

class Progress {
 public:
  // `unit` names what is counted ("spp", "records"). total must be > 0 (else std::invalid_argument).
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
  uint64_t done_ = 0;
  std::string rate_;
  bool printed_ = false;
  size_t drawn_width_ = 0;  // of the bar on screen, to blank a longer previous one

  std::string counts() const;
  void print(const std::string& line, bool final);
};

}  // namespace icvk
