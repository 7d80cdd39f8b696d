// media_reader.h: the scene file's "media" list (docs/scene-format.md, docs/media.md).
// Internal to src/scene.
#pragma once
#include <filesystem>
#include <vector>

#include "scene/json_reader.h"
#include "scene/scene.h"

namespace icvk {

// Reads "media": an array of media, homogeneous or with a density grid from an OpenVDB file
// (resolved against json_dir). Every error names the file and the field: a negative or
// out-of-range coefficient, |g| >= 1, an empty box, a missing or bad grid file, more than
// k_max_scene_media media, two media that overlap, or a kind of medium not supported yet.
std::vector<Medium> read_media(const JsonValue& value, const std::filesystem::path& json_dir);

}  // namespace icvk
