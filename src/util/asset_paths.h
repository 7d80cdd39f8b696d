// asset_paths.h: where named scenes ("cornell-box") are found.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace icvk {

// The directories searched for assets/scenes/NAME.json, in order: $ICVK_ASSET_DIR, then the
// source tree's assets/scenes and the build tree's generated assets (bench-large), as configured.
std::vector<std::filesystem::path> scene_search_dirs();

// A path that exists is returned as is; a bare name ("cornell-box") is looked up as NAME.json in
// scene_search_dirs(). Throws std::runtime_error listing where it looked.
std::filesystem::path resolve_scene_path(const std::string& name_or_path);

}  // namespace icvk
