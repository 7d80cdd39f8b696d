#include "util/paths.h"

#include "util/env.h"

namespace icvk {

std::filesystem::path user_cache_dir() {
  if (std::string dir = env_string("ICVK_CACHE_DIR"); !dir.empty()) return dir;
  if (std::string xdg = env_string("XDG_CACHE_HOME"); !xdg.empty()) return std::filesystem::path(xdg) / "icvk";
  if (std::string home = env_string("HOME"); !home.empty()) return std::filesystem::path(home) / ".cache" / "icvk";
  return {};
}

}  // namespace icvk
