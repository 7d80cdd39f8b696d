#include "util/paths.h"

#include <system_error>

#include "util/env.h"

namespace icvk {

std::filesystem::path user_cache_dir() {
  if (std::string dir = env_string("ICVK_CACHE_DIR"); !dir.empty()) return dir;
  if (std::string xdg = env_string("XDG_CACHE_HOME"); !xdg.empty()) return std::filesystem::path(xdg) / "icvk";
  if (std::string home = env_string("HOME"); !home.empty()) return std::filesystem::path(home) / ".cache" / "icvk";
  return {};
}

bool is_file(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

bool exists_at(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

}  // namespace icvk
