// The preview's CPU parts (host/view/): the camera's look-at arithmetic against the scene loader,
// the controls' invariants, camera-path errors, and the display encoding against write_png's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "scene/scene_loader.h"
#include "view/camera_controls.h"
#include "view/view_image.h"

namespace icvk::view {
namespace {

namespace fs = std::filesystem;

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::path(testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p;
}

TEST(ViewCamera, LookAtGivesTheSceneLoadersCameraBitForBit) {
  const std::string obj = std::string(ICVK_SOURCE_DIR) + "/assets/scenes/cornell-box/CornellBox-Original.obj";
  const fs::path scene = write_file("view_camera.json", R"({"camera": {"position": [0.3, 1.1, 3.9], "target": [0.1, 0.9, 0],
      "up": [0, 1, 0.2], "fov": 40}, "meshes": [{"file": ")" + obj + R"("}]})");
  const Scene s = load_scene(scene);
  const Camera c = to_camera({{0.3f, 1.1f, 3.9f}, {0.1f, 0.9f, 0.0f}, {0.0f, 1.0f, 0.2f}}, s.camera);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(c.position[i], s.camera.position[i]);
    EXPECT_EQ(c.forward[i], s.camera.forward[i]);
    EXPECT_EQ(c.up[i], s.camera.up[i]);
  }
}

TEST(ViewCamera, OrbitKeepsTheDistanceAndNeverFlipsOverThePole) {
  CameraControls c({{0.0f, 1.0f, 4.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 1.0f, 0.0f}}, 2.0f);
  const uint64_t v0 = c.version();
  c.orbit(120.0f, -40.0f);
  EXPECT_GT(c.version(), v0);
  EXPECT_NEAR(glm::length(c.look_at().position - c.look_at().target), 4.0f, 1e-4f);
  EXPECT_NE(c.look_at().position.x, 0.0f);
  c.orbit(0.0f, 1e5f);  // far past the pole: clamped, still a valid camera
  EXPECT_NO_THROW(to_camera(c.look_at(), Camera{}));
  const glm::vec3 dir = glm::normalize(c.look_at().target - c.look_at().position);
  EXPECT_LT(std::fabs(dir.y), 0.9999f);
  c.reset();
  EXPECT_EQ(c.look_at().position, glm::vec3(0.0f, 1.0f, 4.0f));
}

TEST(ViewCamera, LookKeepsThePositionAndMoveKeepsTheFrame) {
  CameraControls c({{0.0f, 1.0f, 4.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 1.0f, 0.0f}}, 2.0f);
  c.look(50.0f, 20.0f);
  EXPECT_EQ(c.look_at().position, glm::vec3(0.0f, 1.0f, 4.0f));
  const glm::vec3 offset = c.look_at().target - c.look_at().position;
  c.move({0.0f, 0.0f, 1.0f}, 0.5f);  // forward, half a second: half the scene size per second
  EXPECT_NEAR(glm::length(c.look_at().position - glm::vec3(0.0f, 1.0f, 4.0f)), 0.5f, 1e-5f);
  EXPECT_NEAR(glm::length(c.look_at().target - c.look_at().position - offset), 0.0f, 1e-5f);
}

TEST(ViewCamera, ZoomNeverReachesTheTarget) {
  CameraControls c({{0.0f, 0.0f, 1.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}}, 1.0f);
  c.zoom(1e4f);
  EXPECT_GT(glm::length(c.look_at().position - c.look_at().target), 0.0f);
  EXPECT_NO_THROW(to_camera(c.look_at(), Camera{}));
}

TEST(ViewCamera, CameraPathErrorsNameTheFileAndKeyframe) {
  auto message = [](const std::string& name, const std::string& text) {
    try {
      read_camera_path(write_file(name, text));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("p1.json", "{}").find("p1.json: expected a non-empty JSON array"), std::string::npos);
  EXPECT_NE(message("p2.json", "[").find("p2.json: not valid JSON"), std::string::npos);
  EXPECT_NE(message("p3.json", R"([{"position": [0,0,1], "target": [0,0,0]}, {"position": [0,0,1]}])")
                .find("keyframe 1: missing 'target'"),
            std::string::npos);
  EXPECT_NE(message("p4.json", R"([{"position": [0,0,1], "target": [0,0,0], "fov": 3}])").find("unknown key 'fov'"),
            std::string::npos);
  EXPECT_NE(message("p5.json", R"([{"position": [0,0,"x"], "target": [0,0,0]}])").find("3 finite numbers"),
            std::string::npos);
  EXPECT_NE(message("p6.json", R"([{"position": [0,1,0], "target": [0,0,0]}])").find("parallel"), std::string::npos);
  EXPECT_NE(message("p7.json", R"([{"position": [1,1,1], "target": [1,1,1]}])").find("must differ"), std::string::npos);
  EXPECT_NE(message("missing/none.json", "").find("cannot open"), std::string::npos);
  EXPECT_EQ(read_camera_path(write_file("ok.json", R"([{"position": [0,0,1], "target": [0,0,0]}])")).size(), 1u);
}

TEST(ViewImage, FinalImageIsWritePngsEncodingForEveryValue) {
  RenderResult r;
  r.width = 512;
  r.height = 512;
  r.color.resize(size_t{3} * r.width * r.height);
  std::mt19937 rng(7);
  for (size_t i = 0; i < r.color.size(); ++i) {
    const uint32_t bits = rng();
    float f = 0.0f;
    if (i % 3 == 0) std::memcpy(&f, &bits, sizeof f);  // any float: NaN, inf, negative, denormal
    else f = std::uniform_real_distribution<float>(0.0f, i % 2 ? 1.1f : 0.004f)(rng);
    r.color[i] = f;
  }
  r.color[0] = std::numeric_limits<float>::quiet_NaN();
  r.color[1] = std::numeric_limits<float>::infinity();
  r.color[2] = 1.0f;
  for (float exposure : {0.0f, -1.5f, 2.0f}) {
    const DisplayImage d = display_image(r, ViewMode::Final, exposure, {}, true);
    const double scale = std::exp2(double(exposure));
    size_t wrong = 0;
    for (size_t i = 0; i < size_t{r.width} * r.height; ++i)
      for (int c = 0; c < 3; ++c)
        wrong += d.pixels[4 * i + size_t(2 - c)] != encode_srgb8(r.color[3 * i + size_t(c)], scale);  // BGRA
    EXPECT_EQ(wrong, 0u) << "exposure " << exposure;
  }
  EXPECT_EQ(encode_srgb8(1.0f, 1.0), 255);
  EXPECT_EQ(encode_srgb8(-1.0f, 1.0), 0);
  EXPECT_EQ(encode_srgb8(0.5f, 1.0), 188);  // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354
}

TEST(ViewImage, CacheModesOfAPathTracedImageSaySoAndShowTheImage) {
  RenderResult r;
  r.width = r.height = 2;
  r.color.assign(12, 0.5f);
  r.depth.assign(4, 1.0f);
  const DisplayImage d = display_image(r, ViewMode::Coverage, 0.0f, {}, false);
  EXPECT_NE(d.note.find("ic only"), std::string::npos);
  EXPECT_EQ(d.pixels[0], 188);
  const DisplayImage e = display_image(r, ViewMode::Error, 0.0f, {}, false);
  EXPECT_NE(e.note.find("no reference"), std::string::npos);
  const DisplayImage f = display_image(r, ViewMode::Error, 0.0f, std::vector<float>(12, 0.5f), false);
  EXPECT_NE(f.note.find("mean 0.00 %"), std::string::npos);
  EXPECT_EQ(f.pixels[2], 255);  // zero error: the ramp's blue end
}

}  // namespace
}  // namespace icvk::view
