#include "util/paths.h"

#include <cstdlib>

namespace icvk {
namespace {
const char* non_empty_env(const char* name) {
  const char* v = std::getenv(name);
  return (v && *v) ? v : nullptr;
}
}  // namespace

std::filesystem::path user_cache_dir() {
  if (const char* dir = non_empty_env("ICVK_CACHE_DIR")) return dir;
  if (const char* xdg = non_empty_env("XDG_CACHE_HOME")) return std::filesystem::path(xdg) / "icvk";
  if (const char* home = non_empty_env("HOME")) return std::filesystem::path(home) / ".cache" / "icvk";
  return {};
}
}  // namespace icvk
