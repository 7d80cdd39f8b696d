#include "util/env.h"

#include <cstdlib>

namespace icvk {

std::string env_string(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : fallback;
}

bool env_flag(const char* name) {
  std::string s = env_string(name);
  return s == "1" || s == "true" || s == "yes" || s == "on";
}

double env_positive_number(const char* name, double fallback) {
  std::string s = env_string(name);
  if (s.empty()) return fallback;
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  return (end != s.c_str() && *end == '\0' && v > 0) ? v : fallback;
}

}  // namespace icvk
