#include "util/fault.h"

#include <signal.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

#include "util/env.h"

namespace icvk {
namespace {

struct InterruptFault {
  std::string phase;  // empty: none asked for
  unsigned nth = 1;
};

InterruptFault parse_interrupt_fault() {
  InterruptFault f;
  const std::string spec = env_string("ICVK_FAULT_INTERRUPT");
  const size_t colon = spec.find(':');
  f.phase = spec.substr(0, colon);
  if (colon != std::string::npos) f.nth = static_cast<unsigned>(std::strtoul(spec.c_str() + colon + 1, nullptr, 10));
  if (f.nth == 0) f.nth = 1;
  return f;
}

}  // namespace

void fault_phase(const char* phase) {
  static const InterruptFault fault = parse_interrupt_fault();
  if (fault.phase.empty() || fault.phase != phase) return;
  static std::mutex mutex;
  static unsigned seen = 0;
  std::lock_guard lock(mutex);
  if (++seen == fault.nth) ::raise(SIGINT);
}

}  // namespace icvk
