#include "view/view_app.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/image_io.h"
#include "view/presenter.h"
#include "view/progressive_renderer.h"
#include "view/view_image.h"
#include "view/view_panel.h"
#include "view/view_window.h"

namespace icvk::view {
namespace {

using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

constexpr double k_frame_s = 1.0 / 60.0;  // frames are capped at 60 per second: the rest is the renderer's
// With no input and no new image, the window presents only this often (the panel's progress):
// on lavapipe a 512 x 512 present costs about 8 ms of CPU, which the renderer shares.
constexpr double k_idle_present_ms = 200.0;

bool any_input(const FrameInput& in) {
  return in.mouse_dx != 0.0 || in.mouse_dy != 0.0 || in.left || in.right || in.scroll != 0.0 || !in.keys_pressed.empty() ||
         in.w || in.a || in.s || in.d || in.q || in.e;
}
constexpr float k_exposure_step = 0.5f;
constexpr float k_max_exposure = 64.0f;  // as icvk render's --exposure

// The scene's size (its bounding box diagonal) and centre, for camera speeds and the orbit target.
std::pair<float, glm::vec3> scene_extent(const Scene& s) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : s.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  if (s.positions.empty()) return {1.0f, glm::vec3(0.0f)};
  return {std::max(glm::length(hi - lo), 1e-3f), 0.5f * (lo + hi)};
}

// The orbit target of the scene's own camera: the point on its view ray nearest the scene's centre.
LookAt home_of(const Scene& s) {
  const auto [size, centre] = scene_extent(s);
  const float along = glm::dot(centre - s.camera.position, s.camera.forward);
  return look_at_of(s.camera, std::max(along, 0.05f * size));
}

RenderOptions job_options(const RenderOptions& base, const PanelControls& c) {
  RenderOptions o = base;
  o.method = c.method;
  o.max_depth = static_cast<uint32_t>(c.max_depth);
  if (o.ic.metric != c.metric) use_metric(o.ic, c.metric);
  o.ic.accuracy = c.accuracy;
  o.ic.error = c.error;
  o.ic.gradients = c.gradients;
  o.ic.neighbor_clamp = c.neighbor_clamp;
  o.ic_initial_records.reset();
  return o;
}

struct KeyframeStats {
  uint32_t frames = 0;
  double first_image_ms = -1.0;  // from the keyframe's job start to its first image (responsiveness)
  double first_level_ms = -1.0;  // ... to its first image with a level of new records (cache)
  uint32_t last_level_saved = 0;  // --level-screenshots: the last level written
  bool advanced = false;          // --advance-at-level moved on while the build ran
  nlohmann::json level_frames = nlohmann::json::array();  // frames that first showed each level
  std::shared_ptr<const ViewSnapshot> final;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1) + 0.5))];
}

void write_exr_of(const std::filesystem::path& path, const Scene& scene, const ViewSnapshot& s) {
  const RenderResult& r = s.result;
  LayeredImage image;
  image.width = r.width;
  image.height = r.height;
  image.layers = {{"", 3, r.color},      {"albedo", 3, r.albedo}, {"normal", 3, r.normal},
                  {"depth", 1, r.depth}, {"direct", 3, r.direct}, {"indirect", 3, r.indirect}};
  if (!r.ic_coverage.empty()) {
    image.layers.push_back({"irradiance", 3, r.ic_irradiance});
    image.layers.push_back({"coverage", 1, r.ic_coverage});
    image.layers.push_back({"records", 3, r.ic_overlay});
  }
  image.attributes = {{"icvk.scene", scene.source.string()},
                      {"icvk.method", s.options.method == RenderMethod::IrradianceCache ? "ic" : "pt"},
                      {"icvk.spp", std::to_string(r.samples_done)},
                      {"icvk.seed", std::to_string(s.options.seed)},
                      {"icvk.device", r.device}};
  write_exr(path, image);
}

nlohmann::json passes_json(const std::vector<PassTime>& passes) {
  nlohmann::json a = nlohmann::json::array();
  for (const PassTime& p : passes) a.push_back({{"name", p.name}, {"ms", p.ms}, {"dispatches", p.dispatches}});
  return a;
}

}  // namespace

int run_view(const ViewSettings& settings) {
  const Scene& scene = settings.scene;
  const uint32_t w = settings.options.width, h = settings.options.height;
  const bool scripted = settings.frames > 0;

  Window window(w, h, "icvk view: " + scene.name);
  vk::ContextOptions present_options = settings.context;
  present_options.instance_extensions = window.instance_extensions();
  present_options.swapchain = true;
  vk::Context present_ctx(present_options);
  Presenter presenter(present_ctx, window.create_surface(present_ctx.instance()), w, h);
  std::unique_ptr<Panel> panel;
  if (settings.panel) panel = std::make_unique<Panel>(window.handle(), present_ctx, presenter);
  ProgressiveRenderer renderer(settings.context, scene, w, h);

  const std::vector<LookAt> path = settings.path.empty() ? std::vector<LookAt>{home_of(scene)} : settings.path;
  CameraControls controls(path[0], scene_extent(scene).first);
  PanelControls c;
  c.method = settings.options.method;
  c.metric = settings.options.ic.metric;
  c.accuracy = settings.options.ic.accuracy;
  c.error = settings.options.ic.error;
  c.gradients = settings.options.ic.gradients;
  c.neighbor_clamp = settings.options.ic.neighbor_clamp;
  c.max_depth = static_cast<int>(settings.options.max_depth);
  c.exposure = settings.exposure;
  c.visible = settings.panel;

  // The scene camera keeps its fov and resolution; keyframes set its position and frame. Until the
  // camera moves, a run without a path renders the scene's camera itself, not its look-at (whose
  // direction would differ by rounding): the same pixels as `icvk render` of the scene.
  const double frame_budget_ms =
      settings.frame_budget_ms >= 0.0 ? settings.frame_budget_ms : renderer.default_frame_budget_ms();
  const uint64_t home_version = controls.version();
  auto submit = [&] {
    ViewJob job;
    const bool scene_camera = settings.path.empty() && controls.version() == home_version;
    job.camera = scene_camera ? scene.camera : to_camera(controls.look_at(), scene.camera);
    job.camera.width = w, job.camera.height = h;
    job.options = job_options(settings.options, c);
    job.frame_budget_ms = frame_budget_ms;
    return renderer.submit(job);
  };
  uint64_t job = submit();
  uint64_t camera_version = controls.version();

  std::shared_ptr<const ViewSnapshot> shown;
  DisplayImage display;
  display.pixels.assign(size_t{w} * h * 4, 0);
  ViewMode shown_mode = c.mode;
  float shown_exposure = c.exposure;
  std::vector<double> frame_ms;
  std::vector<KeyframeStats> keys(path.size());
  nlohmann::json frames_json = nlohmann::json::array();
  size_t key = 0;
  bool save_png = false, save_exr = false;
  uint32_t saved = 0;
  Clock::time_point last = Clock::now(), last_present = last;

  while (!window.should_close()) {
    const Clock::time_point frame_start = Clock::now();
    const double budget = k_frame_s - ms_between(last, frame_start) / 1000.0;
    FrameInput in = window.poll(std::max(budget, 0.0));
    const Clock::time_point now = Clock::now();
    const double poll_ms = ms_between(frame_start, now);
    const float dt = static_cast<float>(ms_between(last, now) / 1000.0);
    last = now;
    renderer.check();

    const bool mouse_free = !panel || !panel->wants_mouse();
    const bool keys_free = !panel || !panel->wants_keyboard();
    if (!scripted) {
      const bool moved = in.mouse_dx != 0.0 || in.mouse_dy != 0.0;  // a held button alone changes nothing
      if (mouse_free && moved && in.left) controls.orbit(static_cast<float>(in.mouse_dx), static_cast<float>(in.mouse_dy));
      if (mouse_free && moved && in.right) controls.look(static_cast<float>(in.mouse_dx), static_cast<float>(in.mouse_dy));
      if (mouse_free && in.scroll != 0.0) controls.zoom(static_cast<float>(in.scroll));
      if (keys_free) {
        const glm::vec3 axes(float(in.d) - float(in.a), float(in.e) - float(in.q), float(in.w) - float(in.s));
        controls.move(axes * (in.shift ? 4.0f : 1.0f), dt);
      }
    }
    if (keys_free) {
      for (int k : in.keys_pressed) {
        if (k == GLFW_KEY_ESCAPE) window.request_close();
        else if (k == GLFW_KEY_R && !scripted) controls.reset();
        else if (k == GLFW_KEY_EQUAL || k == GLFW_KEY_KP_ADD) c.exposure += k_exposure_step;
        else if (k == GLFW_KEY_MINUS || k == GLFW_KEY_KP_SUBTRACT) c.exposure -= k_exposure_step;
        else if (k >= GLFW_KEY_1 && k < GLFW_KEY_1 + k_view_mode_count) c.mode = static_cast<ViewMode>(k - GLFW_KEY_1);
        else if (k == GLFW_KEY_P) save_png = true;
        else if (k == GLFW_KEY_H) save_exr = true;
        else if (k == GLFW_KEY_TAB) c.visible = !c.visible;
      }
    }

    c.exposure = std::clamp(c.exposure, -k_max_exposure, k_max_exposure);

    // The image: the newest snapshot, re-encoded only when it, the mode or the exposure changed.
    std::shared_ptr<const ViewSnapshot> snap = renderer.snapshot();
    const bool news = snap != shown || c.mode != shown_mode || c.exposure != shown_exposure || any_input(in);
    if (!news && !save_png && !save_exr && ms_between(last_present, now) < k_idle_present_ms) continue;
    last_present = now;
    const Clock::time_point encode_start = Clock::now();
    if (snap && (snap != shown || c.mode != shown_mode || c.exposure != shown_exposure)) {
      display = display_image(snap->result, c.mode, c.exposure, settings.reference, presenter.bgra());
      shown = snap, shown_mode = c.mode, shown_exposure = c.exposure;
    }
    const bool current_done = shown && shown->job == job && shown->complete;
    if (scripted && shown && shown->job == job && keys[key].first_image_ms < 0.0) keys[key].first_image_ms = shown->job_ms;
    if (scripted && shown && shown->job == job && shown->levels_done > 0 && keys[key].first_level_ms < 0.0)
      keys[key].first_level_ms = shown->job_ms;

    bool settings_changed = false;
    if (panel) {
      PanelFigures f;
      f.frame_ms = frame_ms.empty() ? 0.0 : frame_ms.back();
      double sum = 0.0;
      for (double m : frame_ms) sum += m;
      f.frame_ms_mean = frame_ms.empty() ? 0.0 : sum / static_cast<double>(frame_ms.size());
      f.status = renderer.status();
      f.device = renderer.device_name();
      f.note = display.note;
      f.snapshot = shown.get();
      settings_changed = panel->build(c, f);
    }

    // Scripted: the last frame of the last keyframe is read back, and with --level-screenshots each
    // frame that first shows a new level of the build (before the build is done).
    const bool final_frame = scripted && key + 1 == path.size() && current_done && keys[key].frames + 1 >= settings.frames;
    const bool new_level = scripted && shown && shown->job == job && shown->levels_done > keys[key].last_level_saved;
    const bool save_level = new_level && !settings.level_screenshots.empty() && shown->levels_done < shown->levels;
    std::vector<uint8_t> shot;
    const bool read_back = final_frame || save_png || save_level;
    const Clock::time_point present_start = Clock::now();
    const double encode_ms = ms_between(encode_start, present_start);
    presenter.frame(display.pixels, [&](VkCommandBuffer cmd) { if (panel) panel->draw(cmd); }, read_back ? &shot : nullptr);
    const Clock::time_point frame_end = Clock::now();
    const double ms = ms_between(frame_start, frame_end);
    frame_ms.push_back(ms);
    // poll: waiting for events (the 60 fps cap); encode: the image and the panel; present: the
    // copy, the overlay pass, the fence and vkQueuePresentKHR.
    frames_json.push_back({{"frame", frame_ms.size() - 1}, {"ms", ms}, {"poll_ms", poll_ms}, {"encode_ms", encode_ms},
                           {"present_ms", ms_between(present_start, frame_end)}, {"keyframe", key}, {"job", job},
                           {"samples", shown ? shown->result.samples_done : 0u},
                           {"records", shown ? shown->result.ic.records : 0u}, {"complete", current_done},
                           {"stage", shown ? shown->stage : ""}, {"levels_done", shown ? shown->levels_done : 0u},
                           {"levels", shown ? shown->levels : 0u}, {"shown_job", shown ? shown->job : 0u}});

    if (save_png && !final_frame) {
      const std::string name = "view-" + scene.name + "-" + std::to_string(saved++) + ".png";
      write_png8(name, presenter.extent().width, presenter.extent().height, shot);
      if (!settings.quiet) std::fprintf(stderr, "icvk view: wrote %s\n", name.c_str());
    }
    save_png = false;
    if (new_level) {
      keys[key].last_level_saved = shown->levels_done;
      keys[key].level_frames.push_back({{"level", shown->levels_done}, {"levels", shown->levels},
                                        {"frame", frame_ms.size() - 1}, {"records", shown->result.ic.records},
                                        {"job_ms", shown->job_ms}, {"complete", shown->complete}});
      if (save_level) {
        const std::string name = settings.level_screenshots.string() + "-key" + std::to_string(key) + "-level" +
                                 std::to_string(shown->levels_done) + ".png";
        write_png8(name, presenter.extent().width, presenter.extent().height, shot);
      }
    }
    if (save_exr && shown) {
      const std::string name = "view-" + scene.name + "-" + std::to_string(saved++) + ".exr";
      write_exr_of(name, scene, *shown);
      if (!settings.quiet) std::fprintf(stderr, "icvk view: wrote %s\n", name.c_str());
    }
    save_exr = false;

    // --advance-at-level: the next keyframe as soon as this one shows that level (a camera move
    // during the build, which cancels it).
    const bool advance = scripted && settings.advance_at_level > 0 && key + 1 < path.size() && shown &&
                         shown->job == job && !shown->complete && shown->levels_done >= settings.advance_at_level;
    if (advance) {
      ++keys[key].frames;
      keys[key].advanced = true;
      keys[key].final = shown;
      controls.set(path[++key]);
    } else if (scripted) {
      ++keys[key].frames;
      if (current_done && keys[key].frames >= settings.frames) {
        keys[key].final = shown;
        if (final_frame) {
          if (!settings.screenshot.empty())
            write_png8(settings.screenshot, presenter.extent().width, presenter.extent().height, shot);
          break;
        }
        controls.set(path[++key]);
      }
    }
    if (settings_changed || controls.version() != camera_version) {
      job = submit();
      camera_version = controls.version();
    }
  }

  // Figures: per keyframe and frame times (scripted runs print them; the tests read the JSON).
  nlohmann::json keys_json = nlohmann::json::array();
  for (size_t k = 0; k < keys.size(); ++k) {
    nlohmann::json j = {{"index", k}, {"frames", keys[k].frames}, {"first_image_ms", keys[k].first_image_ms},
                        {"advanced", keys[k].advanced}, {"level_frames", keys[k].level_frames},
                        {"first_level_ms", keys[k].first_level_ms}};
    if (const ViewSnapshot* s = keys[k].final.get()) {
      const IcStats& ic = s->result.ic;
      j.update({{"samples", s->result.samples_done}, {"job_ms", s->job_ms}, {"records", ic.records},
                {"complete", s->complete}, {"levels_done", s->levels_done}, {"levels", s->levels},
                {"initial_records", ic.initial_records}, {"new_records", ic.records - ic.initial_records},
                {"fallback_pixels", ic.fallback_pixels}, {"passes", passes_json(s->result.passes)}});
      if (scripted && !settings.quiet)
        std::printf("keyframe %zu: %u spp, %u records (%u kept, %u new), done in %.0f ms\n", k, s->result.samples_done,
                    ic.records, ic.initial_records, ic.records - ic.initial_records, s->job_ms);
    }
    keys_json.push_back(j);
  }
  double sum = 0.0;
  for (double m : frame_ms) sum += m;
  const double mean = frame_ms.empty() ? 0.0 : sum / static_cast<double>(frame_ms.size());
  if (scripted && !settings.quiet)
    std::printf("frames %zu: mean %.1f ms, median %.1f ms, 95th percentile %.1f ms, max %.1f ms\n", frame_ms.size(), mean,
                percentile(frame_ms, 0.5), percentile(frame_ms, 0.95), percentile(frame_ms, 1.0));
  if (!settings.stats_json.empty()) {
    nlohmann::json out = {{"render_device", renderer.device_name()},
                          {"present_device", present_ctx.info().name},
                          {"swapchain", {{"width", presenter.extent().width}, {"height", presenter.extent().height},
                                         {"bgra", presenter.bgra()}}},
                          {"frame_ms", {{"mean", mean}, {"median", percentile(frame_ms, 0.5)},
                                        {"p95", percentile(frame_ms, 0.95)}, {"max", percentile(frame_ms, 1.0)}}},
                          {"keyframes", keys_json},
                          {"frames", frames_json}};
    const std::string text = out.dump(2) + "\n";
    AtomicFile file(settings.stats_json);
    file.write(text.data(), text.size());
    file.commit();
  }
  if (scripted && (key + 1 != path.size() || !keys.back().final)) {
    std::fprintf(stderr, "icvk view: the window was closed before the camera path finished\n");
    return 1;
  }
  return 0;
}

}  // namespace icvk::view
