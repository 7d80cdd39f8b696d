// The preview's CPU parts (host/view/): the camera's look-at arithmetic against the scene loader,
// the controls' invariants, camera-path errors and sizes, the window layout (docked panel, HiDPI)
// and the resize debounce, and the display encoding against write_png's.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "scene/scene_loader.h"
#include "view/camera_controls.h"
#include "view/view_image.h"
#include "view/view_layout.h"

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

TEST(ViewCamera, KeyframeSizesAreWholeNumbersInRangeAndErrorsNameTheKeyframe) {
  auto message = [](const std::string& name, const std::string& size) {
    try {
      read_camera_path(write_file(name, R"([{"position": [0,0,1], "target": [0,0,0]},
                                            {"position": [0,0,1], "target": [0,0,0], "size": )" + size + "}]"));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const char* bad : {"[15, 100]", "[100, 8193]", "[128.5, 100]", "[\"128\", 100]", "[128]", "[128, 100, 1]",
                          "128", "[-128, 100]", "[1e30, 100]"}) {
    const std::string m = message("size.json", bad);
    EXPECT_NE(m.find("size.json: keyframe 1: 'size' must be [width, height], whole numbers from 16 to 8192"),
              std::string::npos)
        << bad << ": " << m;
  }
  const std::vector<Keyframe> k = read_camera_path(write_file("sizes.json", R"([{"position": [0,0,1], "target": [0,0,0]},
      {"position": [0,0,1], "target": [0,0,0], "size": [128, 112]},
      {"position": [0,0,1], "target": [0,0,0], "size": [16.0, 8192]}])"));
  ASSERT_EQ(k.size(), 3u);
  EXPECT_EQ(k[0].width, 0u);  // no size: the window keeps its own
  EXPECT_EQ(k[1].width, 128u);
  EXPECT_EQ(k[1].height, 112u);
  EXPECT_EQ(k[2].width, 16u);
  EXPECT_EQ(k[2].height, 8192u);
}

TEST(ViewLayout, OverUsesTheWholeWindowAndDockLeavesTheColumnAtTheRight) {
  const ViewLayout over = view_layout({800, 600}, false, 1.0f);
  EXPECT_EQ(over.image, (Size2{800, 600}));
  EXPECT_EQ(over.column_width, 0u);
  const ViewLayout dock = view_layout({800, 600}, true, 1.0f);
  EXPECT_EQ(dock.column_width, k_dock_column_px);
  EXPECT_EQ(dock.image, (Size2{800 - k_dock_column_px, 600}));
  EXPECT_EQ(dock.column_x, dock.image.width);  // the column starts where the image ends
  // HiDPI: the column is as wide on screen, twice the pixels.
  const ViewLayout hidpi = view_layout({1600, 1200}, true, 2.0f);
  EXPECT_EQ(hidpi.column_width, 2 * k_dock_column_px);
  EXPECT_EQ(hidpi.image, (Size2{1600 - 2 * k_dock_column_px, 1200}));
  EXPECT_EQ(view_layout({1000, 500}, true, 1.25f).column_width, 400u);
  // A narrow window: the column takes at most half, the image keeps the rest.
  const ViewLayout narrow = view_layout({401, 100}, true, 1.0f);
  EXPECT_EQ(narrow.column_width, 200u);
  EXPECT_EQ(narrow.image, (Size2{201, 100}));
  EXPECT_EQ(view_layout({1, 1}, true, 1.0f).image, (Size2{1, 1}));
  EXPECT_EQ(view_layout({800, 600}, true, std::numeric_limits<float>::quiet_NaN()).column_width, k_dock_column_px);
}

TEST(ViewLayout, TheCopiedPartNeverLeavesTheImageOrTheWindow) {
  EXPECT_EQ(copy_extent({96, 96}, {128, 112}), (Size2{96, 96}));   // a grown window before its render
  EXPECT_EQ(copy_extent({128, 112}, {96, 96}), (Size2{96, 96}));   // a shrunk one
  EXPECT_EQ(copy_extent({128, 50}, {96, 96}), (Size2{96, 50}));
  EXPECT_EQ(copy_extent({480, 600}, {800, 600}), (Size2{480, 600}));  // docked
}

TEST(ViewLayout, PanelModes) {
  EXPECT_EQ(parse_panel_mode("over"), PanelMode::Over);
  EXPECT_EQ(parse_panel_mode("dock"), PanelMode::Dock);
  EXPECT_EQ(parse_panel_mode("off"), PanelMode::Off);
  EXPECT_FALSE(parse_panel_mode("docked").has_value());
  for (PanelMode m : {PanelMode::Over, PanelMode::Dock, PanelMode::Off}) EXPECT_EQ(parse_panel_mode(panel_mode_name(m)), m);
}

TEST(ViewLayout, ADragResizeGivesOneSizeOnceItHasSettled) {
  using namespace std::chrono_literals;
  const SizeDebounce::Clock::time_point t0{};
  SizeDebounce d({96, 96}, 150ms);
  EXPECT_FALSE(d.update({96, 96}, t0).has_value());
  EXPECT_TRUE(d.settled());
  // A drag: a new size every frame for half a second; none is taken while it changes.
  for (int i = 1; i <= 30; ++i)
    EXPECT_FALSE(d.update({96u + uint32_t(i), 96u + uint32_t(i)}, t0 + i * 16ms).has_value()) << i;
  EXPECT_FALSE(d.settled());
  EXPECT_FALSE(d.update({126, 126}, t0 + 30 * 16ms + 100ms).has_value());  // stopped, not long enough
  const std::optional<Size2> taken = d.update({126, 126}, t0 + 30 * 16ms + 150ms);
  ASSERT_TRUE(taken.has_value());
  EXPECT_EQ(*taken, (Size2{126, 126}));
  d.taken(*taken);
  EXPECT_TRUE(d.settled());
  EXPECT_FALSE(d.update({126, 126}, t0 + 2s).has_value());
  // Back to the size it has before the time is up: nothing to do.
  EXPECT_FALSE(d.update({200, 200}, t0 + 3s).has_value());
  EXPECT_FALSE(d.update({126, 126}, t0 + 3s + 10ms).has_value());
  EXPECT_TRUE(d.settled());
  EXPECT_FALSE(d.update({126, 126}, t0 + 4s).has_value());
  // Minimized (0x0): never a size to render.
  EXPECT_FALSE(d.update({0, 0}, t0 + 5s).has_value());
  EXPECT_FALSE(d.update({0, 0}, t0 + 6s).has_value());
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
  // A reference of another size (the window was resized): said so, never read out of bounds.
  const DisplayImage g = display_image(r, ViewMode::Error, 0.0f, std::vector<float>(3, 0.5f), false);
  EXPECT_NE(g.note.find("not the image's size (2x2)"), std::string::npos);
  const DisplayImage f = display_image(r, ViewMode::Error, 0.0f, std::vector<float>(12, 0.5f), false);
  EXPECT_NE(f.note.find("mean 0.00 %"), std::string::npos);
  EXPECT_EQ(f.pixels[2], 255);  // zero error: the ramp's blue end
}

}  // namespace
}  // namespace icvk::view
