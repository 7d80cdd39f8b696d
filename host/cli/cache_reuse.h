// cache_reuse.h: `icvk render --cache-in FILE / --cache-out FILE` (docs/cache-file.md): records read
// from a cache file are checked against the scene and the render before they are used, and the
// records a render ends with are written with what they were made for.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "commands.h"
#include "render/render_types.h"

namespace icvk::cli {

// Throws std::runtime_error when the cache options do not fit the rest of the command line
// (anything but --method ic, --ic-reuse-only without --cache-in, the same file in and out is fine).
void check_cache_options(const RenderCliOptions& cli);

// What a cache file must agree with: the scene's hash and the origin of its tables.
struct SceneIdentity {
  uint64_t hash = 0;
  glm::dvec3 origin{0.0};
};
SceneIdentity scene_identity(const Scene& scene);

// Reads `path` and checks it: the scene hash, the settings that decide what a record means (an
// error each), the others (reported on stderr unless quiet), and whether the records fit this
// render's cache. Returns the records in this scene's table space, radiance records with their
// coefficients (whether their order is this render's, the render checks: it knows the order).
std::shared_ptr<const CacheRecords> load_cache(const std::filesystem::path& path, const Scene& scene,
                                                             const SceneIdentity& id, const RenderOptions& options,
                                                             bool quiet);

// Writes the records `r` ended with (atomically).
void save_cache(const std::filesystem::path& path, const Scene& scene, const SceneIdentity& id,
                const RenderOptions& options, const RenderResult& r);

}  // namespace icvk::cli
