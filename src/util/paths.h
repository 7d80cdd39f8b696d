#pragma once
#include <filesystem>

namespace icvk {
// Where icvk keeps caches that may be deleted at any time (pipeline caches):
// $ICVK_CACHE_DIR, else $XDG_CACHE_HOME/icvk, else $HOME/.cache/icvk. Empty if none is known.
std::filesystem::path user_cache_dir();

// Whether `path` names a regular file (a symbolic link to one counts), without throwing: a name the
// system refuses (too long, a component that is not a directory) is simply not a file, so callers
// report it as the input error it is (tests/fuzz/regressions/obj).
bool is_file(const std::filesystem::path& path);
// Whether anything exists at `path`, without throwing.
bool exists_at(const std::filesystem::path& path);
}  // namespace icvk
