#pragma once
#include <filesystem>

namespace icvk {
// Where icvk keeps caches that may be deleted at any time (pipeline caches):
// $ICVK_CACHE_DIR, else $XDG_CACHE_HOME/icvk, else $HOME/.cache/icvk. Empty if none is known.
std::filesystem::path user_cache_dir();
}  // namespace icvk
