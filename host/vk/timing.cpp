#include "vk/timing.h"

#include <algorithm>
#include <cstdio>

namespace icvk::vk {

void TimingTable::add(std::string_view pass, double ms) {
  auto it = std::find_if(rows_.begin(), rows_.end(), [&](const PassTiming& r) { return r.name == pass; });
  if (it == rows_.end()) {
    rows_.push_back({std::string(pass), 0.0, 0});
    it = rows_.end() - 1;
  }
  it->total_ms += ms;
  it->count += 1;
}

const PassTiming* TimingTable::find(std::string_view pass) const {
  auto it = std::find_if(rows_.begin(), rows_.end(), [&](const PassTiming& r) { return r.name == pass; });
  return it == rows_.end() ? nullptr : &*it;
}

double TimingTable::total_ms() const {
  double t = 0;
  for (const PassTiming& r : rows_) t += r.total_ms;
  return t;
}

std::string TimingTable::format() const {
  size_t width = 4;
  for (const PassTiming& r : rows_) width = std::max(width, r.name.size());
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-*s %12s %7s %12s\n", static_cast<int>(width), "pass", "GPU ms", "runs", "ms/run");
  out += line;
  for (const PassTiming& r : rows_) {
    std::snprintf(line, sizeof line, "%-*s %12.3f %7u %12.3f\n", static_cast<int>(width), r.name.c_str(), r.total_ms, r.count,
                  r.count ? r.total_ms / r.count : 0.0);
    out += line;
  }
  std::snprintf(line, sizeof line, "%-*s %12.3f\n", static_cast<int>(width), "total", total_ms());
  out += line;
  return out;
}

}  // namespace icvk::vk
