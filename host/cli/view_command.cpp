// `icvk view`: the interactive preview window (host/view/). This file turns the command line into
// ViewSettings; the window, its frame loop and the progressive renderer live under host/view/.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <iostream>
#include <stdexcept>

#include "cli_parsing.h"
#include "commands.h"
#include "io/image_io.h"
#include "methods/render_methods.h"
#include "scene/scene_loader.h"
#include "util/asset_paths.h"
#include "view/view_app.h"
#include "view/view_window.h"

namespace icvk::cli {
namespace {

view::ViewSettings view_settings(const GlobalOptions& global, const ViewCliOptions& cli) {
  view::ViewSettings s;
  s.scene = load_scene(resolve_scene_path(cli.scene));
  if (!global.quiet) {
    for (const std::string& w : s.scene.warnings) std::cerr << "icvk: warning: " << w << "\n";
  }
  if (cli.camera) select_camera(s.scene, *cli.camera);
  RenderOptions& o = s.options;
  o = default_render_options(s.scene);
  if (!cli.resolution.empty()) std::tie(o.width, o.height) = *parse_resolution(cli.resolution);
  if (s.scene.camera_framed) s.scene.camera = framed_camera(s.scene, o.width, o.height);
  if (!cli.method.empty()) o.method = parse_method(cli.method, MethodSet::Preview);
  if (cli.spp) o.spp = *cli.spp;
  else if (o.method == RenderMethod::IrradianceCache) o.spp = std::min(o.spp, ic_default_direct_spp(s.scene));
  if (cli.seed) o.seed = *cli.seed;
  if (cli.max_depth) o.max_depth = *cli.max_depth;
  o.ic = ic_settings_from(cli.ic);
  s.context = context_options(global);
  if (!cli.camera_path.empty()) s.path = view::read_camera_path(cli.camera_path);
  s.frames = cli.frames.value_or(0);
  if (!cli.screenshot.empty() && s.frames == 0) throw std::runtime_error("--screenshot needs --frames (a scripted run)");
  s.screenshot = cli.screenshot;
  s.level_screenshots = cli.level_screenshots;
  s.advance_at_level = cli.advance_at_level.value_or(0);
  if (!cli.inspect.empty()) {
    const size_t comma = cli.inspect.find(',');
    uint32_t x = 0, y = 0;
    const char* text = cli.inspect.data();
    const auto [xe, xerr] = std::from_chars(text, text + (comma == std::string::npos ? 0 : comma), x);
    const auto [ye, yerr] = std::from_chars(text + comma + 1, text + cli.inspect.size(), y);
    if (comma == std::string::npos || xerr != std::errc() || xe != text + comma || yerr != std::errc() ||
        ye != text + cli.inspect.size() || x >= o.width || y >= o.height)
      throw std::runtime_error("--inspect " + cli.inspect + ": expected X,Y, a pixel of the " + std::to_string(o.width) +
                               "x" + std::to_string(o.height) + " image");
    s.inspect = std::pair(x, y);
  }
  if ((!s.level_screenshots.empty() || s.advance_at_level > 0) && s.frames == 0)
    throw std::runtime_error("--level-screenshots and --advance-at-level need --frames (a scripted run)");
  s.stats_json = cli.stats_json;
  if (!s.screenshot.empty()) check_writable(s.screenshot);
  if (!s.stats_json.empty()) check_writable(s.stats_json);
  if (!cli.reference.empty()) {
    const LayeredImage ref = read_exr(cli.reference);
    const ImageLayer* main = ref.find("");
    if (!main || main->channels != 3) throw std::runtime_error(cli.reference + ": no RGB image layer");
    if (ref.width != o.width || ref.height != o.height)
      throw std::runtime_error(cli.reference + ": the reference is " + std::to_string(ref.width) + "x" +
                               std::to_string(ref.height) + ", the view " + std::to_string(o.width) + "x" +
                               std::to_string(o.height) + " (give --resolution)");
    s.reference = main->data;
  }
  s.exposure = cli.exposure;
  s.frame_budget_ms = cli.frame_budget.value_or(-1.0f);
  // --no-panel is --panel off; the two together only if they agree.
  s.panel = cli.panel.empty() ? view::PanelMode::Over : *view::parse_panel_mode(cli.panel);
  if (cli.no_panel) {
    if (!cli.panel.empty() && s.panel != view::PanelMode::Off)
      throw std::runtime_error("--no-panel contradicts --panel " + cli.panel);
    s.panel = view::PanelMode::Off;
  }
  s.quiet = global.quiet;
  return s;
}

}  // namespace

CLI::App* add_view_command(CLI::App& app, ViewCliOptions& v) {
  CLI::App* cmd = app.add_subcommand("view", "Interactive preview window: orbit/fly camera, progressive pt or ic, overlay panel");
  cmd->fallthrough();
  cmd->footer("Controls: docs/preview.md. Without a display use `icvk render`.");
  cmd->add_option("SCENE", v.scene, "Scene name (e.g. cornell-box) or a .json/.obj/.gltf/.glb file")->required();
  cmd->add_option("--camera", v.camera, "Start from the scene file's camera N (0-based; glTF cameras); default: its first");
  cmd->add_option("--method", v.method, method_list(MethodSet::Preview, true) + "; default: pt")
      ->check(CLI::IsMember(method_names(MethodSet::Preview)));
  cmd->add_option("--spp", v.spp, "Samples per pixel to accumulate (ic: of the direct pass)")->check(CLI::Range(1u, 1000000u));
  cmd->add_option("--resolution", v.resolution,
                  "Starting window size WxH (the image: the window's pixels, less a docked panel); "
                  "default: the scene camera's")
      ->check(resolution_check());
  cmd->add_option("--seed", v.seed, "Random seed; default: the scene's");
  cmd->add_option("--max-depth", v.max_depth, "Bounces, 1 = direct lighting only")->check(CLI::Range(1u, 64u));
  add_ic_settings_options(cmd, v.ic, "Irradiance cache (--method ic)");
  cmd->add_option("--exposure", v.exposure, "Exposure in stops")->check(CLI::Range(-64.0f, 64.0f));
  cmd->add_option("--frame-budget", v.frame_budget,
                  "Longest GPU submission of the renderer in ms (0: whole passes); default 50 on a CPU device, 8 on a GPU")
      ->check(CLI::Range(0.0f, 10000.0f));
  cmd->add_option("--reference", v.reference, "An EXR of the same size for the error view");
  cmd->add_option("--panel", v.panel,
                  "over: the panel floats over the image (default); dock: in a column beside it; off: none")
      ->check(CLI::IsMember({"over", "dock", "off"}));
  cmd->add_flag("--no-panel", v.no_panel, "No panel (the window shows the image alone): --panel off");
  const char* script = "Scripted runs (tests)";
  cmd->add_option("--frames", v.frames, "Show each keyframe for at least N frames and until its render is done, then exit")
      ->check(CLI::Range(1u, 1000000u))
      ->group(script);
  cmd->add_option("--camera-path", v.camera_path,
                  "JSON array of keyframes {\"position\", \"target\", \"up\", \"size\": [w, h] (resizes the window)}")
      ->group(script);
  cmd->add_option("--screenshot", v.screenshot, "Write the last frame's swapchain image to this PNG")->group(script);
  cmd->add_option("--stats-json", v.stats_json, "Write per-frame times, record counts and pass times as JSON")->group(script);
  cmd->add_option("--level-screenshots", v.level_screenshots,
                  "PNG prefix: PREFIX-keyK-levelL.png of the first frame showing each level before the build is done")
      ->group(script);
  cmd->add_option("--inspect", v.inspect, "X,Y: the pixel inspector's records at that pixel, in the --stats-json")
      ->group(script);
  cmd->add_option("--advance-at-level", v.advance_at_level,
                  "Move to the next keyframe as soon as this level of the build is shown (a move during the build)")
      ->check(CLI::Range(1u, 64u))
      ->group(script);
  return cmd;
}

int run_view(const GlobalOptions& global, const ViewCliOptions& cli) {
  const view::ViewSettings settings = view_settings(global, cli);
  try {
    return view::run_view(settings);
  } catch (const view::NoDisplayError& e) {
    std::cerr << "icvk view: no display (" << e.what() << "); use icvk render for headless images\n";
    return 1;
  }
}

}  // namespace icvk::cli
