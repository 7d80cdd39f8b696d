// media_reader.h: the scene file's "media" list (docs/scene-format.md, docs/media.md).
// Internal to src/scene.
#pragma once
#include <vector>

#include "scene/json_reader.h"
#include "scene/scene.h"

namespace icvk {

// Reads "media": an array of homogeneous media. Every error names the file and the field: a
// negative or out-of-range coefficient, |g| >= 1, an empty box, more than k_max_scene_media
// media, two media that overlap, or a kind of medium icvk does not support yet.
std::vector<Medium> read_media(const JsonValue& value);

}  // namespace icvk
