// user_cache_dir() (src/util/paths.h): where the pipeline cache goes. The precedence
// ICVK_CACHE_DIR > XDG_CACHE_HOME/icvk > HOME/.cache/icvk is what the test environment relies on
// to keep caches inside the build tree, and empty values must count as unset (as the XDG spec
// says for XDG_CACHE_HOME).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <optional>
#include <string>

#include "util/paths.h"

namespace {

// Saves the variables the function reads and restores them when the test ends, so tests do not
// leak into each other or into the rest of the process.
class CacheEnvironment : public ::testing::Test {
 protected:
  static constexpr const char* k_names[] = {"ICVK_CACHE_DIR", "XDG_CACHE_HOME", "HOME"};

  void SetUp() override {
    for (size_t i = 0; i < std::size(k_names); ++i) {
      const char* v = std::getenv(k_names[i]);
      saved_[i] = v ? std::optional<std::string>(v) : std::nullopt;
      unsetenv(k_names[i]);
    }
  }
  void TearDown() override {
    for (size_t i = 0; i < std::size(k_names); ++i) {
      if (saved_[i]) setenv(k_names[i], saved_[i]->c_str(), 1);
      else unsetenv(k_names[i]);
    }
  }
  static void set(const char* name, const char* value) { setenv(name, value, 1); }

 private:
  std::optional<std::string> saved_[std::size(k_names)];
};

using std::filesystem::path;

TEST_F(CacheEnvironment, IcvkCacheDirWins) {
  set("ICVK_CACHE_DIR", "/tmp/icvk-explicit");
  set("XDG_CACHE_HOME", "/tmp/xdg");
  set("HOME", "/tmp/home");
  EXPECT_EQ(icvk::user_cache_dir(), path("/tmp/icvk-explicit"));
}

TEST_F(CacheEnvironment, XdgCacheHomeBeatsHome) {
  set("XDG_CACHE_HOME", "/tmp/xdg");
  set("HOME", "/tmp/home");
  EXPECT_EQ(icvk::user_cache_dir(), path("/tmp/xdg") / "icvk");
}

TEST_F(CacheEnvironment, HomeIsTheFallback) {
  set("HOME", "/tmp/home");
  EXPECT_EQ(icvk::user_cache_dir(), path("/tmp/home") / ".cache" / "icvk");
}

TEST_F(CacheEnvironment, EmptyValuesAreIgnored) {
  set("ICVK_CACHE_DIR", "");
  set("XDG_CACHE_HOME", "/tmp/xdg");
  set("HOME", "/tmp/home");
  EXPECT_EQ(icvk::user_cache_dir(), path("/tmp/xdg") / "icvk");
  set("XDG_CACHE_HOME", "");
  EXPECT_EQ(icvk::user_cache_dir(), path("/tmp/home") / ".cache" / "icvk");
  set("HOME", "");
  EXPECT_TRUE(icvk::user_cache_dir().empty());
}

TEST_F(CacheEnvironment, NothingKnownGivesEmpty) { EXPECT_TRUE(icvk::user_cache_dir().empty()); }

}  // namespace
