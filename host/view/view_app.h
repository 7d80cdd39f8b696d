// view_app.h: `icvk view`, the interactive preview: the window, its frame loop and the scripted
// mode the tests drive (a camera path, a frame count, a screenshot and per-frame statistics).
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <utility>
#include <vector>

#include "render/render_types.h"
#include "scene/scene.h"
#include "view/camera_controls.h"
#include "view/view_layout.h"
#include "vk/context.h"

namespace icvk::view {

struct ViewSettings {
  Scene scene;
  RenderOptions options;  // width x height is the window's starting size; the render follows the window
  vk::ContextOptions context;
  // Scripted mode (frames > 0): each keyframe of `path` (none: the scene's camera) is shown for at
  // least `frames` frames and until its render is complete (a keyframe with a size first resizes
  // the window and waits for the render of that size); then the last frame is read back into
  // `screenshot` and the window closes.
  std::vector<Keyframe> path;
  uint32_t frames = 0;
  std::filesystem::path screenshot, stats_json;
  // Scripted: PNGs PREFIX-keyK-levelL.png of the first frame that shows each level before the
  // build is done; and a move to the next keyframe as soon as a level this high is shown (0: off).
  std::filesystem::path level_screenshots;
  uint32_t advance_at_level = 0;
  // Scripted: the pixel inspector at this image pixel (x, y), written to the stats JSON.
  std::optional<std::pair<uint32_t, uint32_t>> inspect;
  // The renderer's longest submission (ms): < 0 the device's default (progressive_renderer.h), 0 none.
  double frame_budget_ms = -1.0;
  std::vector<float> reference;  // RGB, same size, for the error view (empty: none)
  float exposure = 0.0f;
  PanelMode panel = PanelMode::Over;
  bool quiet = false;
};

// Runs the window until it is closed (or the script ends). Returns the exit code; throws
// NoDisplayError (view_window.h) when there is no display.
int run_view(const ViewSettings& settings);

}  // namespace icvk::view
