#include "util/progress.h"

#include <unistd.h>

#include <cstdio>
#include <stdexcept>

#include "util/env.h"

namespace icvk {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto k_tty_interval = std::chrono::milliseconds(100);
constexpr auto k_plain_interval = std::chrono::seconds(5);
constexpr uint64_t k_bar_width = 20;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// "0:12", "12:05", "1:02:03".
std::string clock_text(double seconds) {
  const auto total = static_cast<long long>(seconds + 0.5);
  const long long h = total / 3600, m = total / 60 % 60, s = total % 60;
  char text[48];
  if (h > 0) std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", h, m, s);
  else std::snprintf(text, sizeof text, "%lld:%02lld", m, s);
  return text;
}

}  // namespace

Progress::Progress(std::string label, uint64_t total, std::string unit, bool quiet)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), quiet_(quiet),
      tty_(::isatty(STDERR_FILENO) == 1), start_(Clock::now()), last_print_(start_) {
  if (total_ == 0) throw std::invalid_argument("Progress '" + label_ + "': total must be > 0");
  const std::string mode = env_string("ICVK_PROGRESS");
  if (mode == "off") quiet_ = true;
  else if (mode == "tty") tty_ = true;
  else if (mode == "plain") tty_ = false;
}

Progress::~Progress() {
  try {
    finish();
  } catch (...) {  // a destructor must not throw; losing the last line is harmless
  }
}

// " 48/128 spp": done right-aligned to the width of total, so the bar does not jitter.
std::string Progress::counts() const {
  const std::string total = std::to_string(total_);
  std::string done = std::to_string(done_);
  if (done.size() < total.size()) done.insert(0, total.size() - done.size(), ' ');
  return done + "/" + total + " " + unit_;
}

void Progress::update(uint64_t done, const std::string& rate_text) {
  done_ = done < total_ ? done : total_;
  rate_ = rate_text;
  if (quiet_ || finished_) return;
  const Clock::time_point now = Clock::now();
  if (printed_ && now - last_print_ < (tty_ ? Clock::duration(k_tty_interval) : Clock::duration(k_plain_interval)))
    return;
  last_print_ = now;

  // ETA: the remaining work at the average rate so far.
  const double elapsed = seconds_since(start_);
  const std::string eta =
      done_ == 0 ? "--:--" : clock_text(elapsed * static_cast<double>(total_ - done_) / static_cast<double>(done_));
  std::string tail = rate_.empty() ? "" : "  " + rate_;
  tail += "  ETA " + eta;
  if (tty_) {
    print(counts() + tail, false);
  } else {
    const auto percent = static_cast<unsigned>(100 * done_ / total_);
    print(counts() + " (" + std::to_string(percent) + "%)" + tail, false);
  }
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (quiet_) return;
  const std::string how = done_ == total_ ? "done in " : "stopped after ";
  print(counts() + (rate_.empty() ? "" : "  " + rate_) + "  " + how + clock_text(seconds_since(start_)), true);
}

// On a terminal: "\r<label> [####----] <text>", padded to blank what a longer previous line left,
// and a newline only at the end. Otherwise "<label> <text>\n".
void Progress::print(const std::string& text, bool final) {
  std::string line;
  if (tty_) {
    const uint64_t filled = k_bar_width * done_ / total_;
    line = label_ + " [" + std::string(filled, '#') + std::string(k_bar_width - filled, '-') + "] " + text;
    const size_t width = line.size();
    if (width < drawn_width_) line.append(drawn_width_ - width, ' ');
    drawn_width_ = width;
    line.insert(0, "\r");
    if (final) line += "\n";
  } else {
    line = label_ + " " + text + "\n";
  }
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
  printed_ = true;
}

}  // namespace icvk
