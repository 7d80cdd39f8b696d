#include "util/asset_paths.h"

#include <stdexcept>

#include "util/env.h"
#include "util/paths.h"

namespace icvk {

std::vector<std::filesystem::path> scene_search_dirs() {
  std::vector<std::filesystem::path> dirs;
  std::string env = env_string("ICVK_ASSET_DIR");
  if (!env.empty()) dirs.emplace_back(env);
  dirs.emplace_back(ICVK_SOURCE_SCENE_DIR);
  dirs.emplace_back(ICVK_BUILD_ASSET_DIR);
  return dirs;
}

std::filesystem::path resolve_scene_path(const std::string& name_or_path) {
  std::filesystem::path p(name_or_path);
  // A regular file only: a directory of the same name (assets/scenes/cornell-box/) is not a scene.
  if (is_file(p)) return p;
  bool bare = p.parent_path().empty() && !p.has_extension();
  if (!bare) {
    throw std::runtime_error(name_or_path + (exists_at(p) ? ": not a file" : ": no such file"));
  }
  std::string looked;
  for (const std::filesystem::path& dir : scene_search_dirs()) {
    std::filesystem::path candidate = dir / (name_or_path + ".json");
    if (is_file(candidate)) return candidate;
    looked += "\n  " + candidate.string();
  }
  throw std::runtime_error("no scene named '" + name_or_path + "'; looked for:" + looked);
}

}  // namespace icvk
