// scene_dir.h: a temporary directory per test, removed with it, that loads scenes written inline
// as JSON (for tests whose scenes are a few lines of text).
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "scene/scene_loader.h"

namespace icvk::test {

class SceneDir {
 public:
  explicit SceneDir(const std::string& prefix) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (prefix + "_" + std::string(info ? info->name() : "test") + "_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
  }
  ~SceneDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  SceneDir(const SceneDir&) = delete;
  SceneDir& operator=(const SceneDir&) = delete;

  // The scene `json`, written to scene.json here and loaded.
  Scene load(const std::string& json) const {
    const std::filesystem::path p = dir_ / "scene.json";
    std::ofstream(p, std::ios::binary) << json;
    return load_scene(p);
  }
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

}  // namespace icvk::test
