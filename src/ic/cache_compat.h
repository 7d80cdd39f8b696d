// cache_compat.h: whether a cache file's records may serve a render (`icvk render --cache-in`).
// Records answer "what indirect light reaches this point": a different metric, bounce count or
// cache_direct makes them answer another question, so those are errors. Settings that shaped only
// where records were placed or how big they are (accuracy, rays, footprints, fix-ups) leave each
// record a valid one; a difference there is reported, not refused.
#pragma once
#include <string>
#include <vector>

#include "ic/cache_file.h"

namespace icvk {

struct CacheCompatibility {
  std::vector<std::string> errors;  // each: "metric: the file's ward, this render's tl"
  std::vector<std::string> notes;   // allowed differences, same form
};

CacheCompatibility compare_cache_settings(const CacheFileSettings& file, const CacheFileSettings& render);

// The k_ic_* bits that are set, by name ("gradients behind-test ..."; "none").
std::string describe_flags(uint32_t flags);

}  // namespace icvk
