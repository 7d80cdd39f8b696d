#include "view/view_app.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "io/atomic_file.h"
#include "io/image_io.h"
#include "view/pixel_inspector.h"
#include "view/presenter.h"
#include "view/resizable_renderer.h"
#include "view/view_image.h"
#include "view/view_layout.h"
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
// A camera move waits at most this long for the running job's first image (see the frame loop).
constexpr double k_max_move_defer_ms = 1000.0;

bool any_input(const FrameInput& in) {
  return in.mouse_dx != 0.0 || in.mouse_dy != 0.0 || in.left || in.right || in.scroll != 0.0 || !in.keys_pressed.empty() ||
         in.w || in.a || in.s || in.d || in.q || in.e || in.clicked;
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
  uint32_t last_level_seen = 0;   // the highest level of the build shown so far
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
  if (!r.volume.empty()) image.layers.push_back({"volume", 3, r.volume});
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

// The pixel inspector's last result (scripted --inspect: the tests compare it with the splat).
nlohmann::json inspect_json(const std::optional<PixelRecords>& p) {
  if (!p) return nullptr;
  nlohmann::json records = nlohmann::json::array();
  for (size_t k = 0; k < p->records.size(); ++k)
    records.push_back({{"index", p->records[k].index}, {"level", p->levels[k]}, {"weight", p->records[k].weight}});
  nlohmann::json j = {{"x", p->x}, {"y", p->y}, {"surface", p->surface}, {"weight_sum", p->weight_sum},
                      {"value", {p->value.x, p->value.y, p->value.z}}, {"records", records}};
  if (p->snapshot && p->surface) {
    const RenderResult& r = p->snapshot->result;
    const size_t i = size_t{p->y} * r.width + p->x;
    j["splat_coverage"] = r.ic_coverage[i];  // the GPU's weight sum at the pixel
    j["splat_value"] = {r.ic_irradiance[3 * i], r.ic_irradiance[3 * i + 1], r.ic_irradiance[3 * i + 2]};
  }
  return j;
}

}  // namespace

int run_view(const ViewSettings& settings) {
  const Scene& scene = settings.scene;
  const bool scripted = settings.frames > 0;

  Window window(settings.options.width, settings.options.height, "icvk view: " + scene.name);
  vk::ContextOptions present_options = settings.context;
  present_options.instance_extensions = window.instance_extensions();
  present_options.swapchain = true;
  vk::Context present_ctx(present_options);
  // Framebuffer pixels, not window coordinates: on a HiDPI display the render has the display's
  // resolution. 0x0 only while minimized, which a new window is not.
  Size2 framebuffer = window.framebuffer_size();
  if (framebuffer.empty()) framebuffer = {settings.options.width, settings.options.height};
  Presenter presenter(present_ctx, window.create_surface(present_ctx.instance()), framebuffer);
  std::unique_ptr<Panel> panel;
  float panel_scale = window.content_scale();
  if (settings.panel != PanelMode::Off) {
    panel = std::make_unique<Panel>(window.handle(), present_ctx, presenter);
    panel->set_scale(panel_scale);
  }

  PanelControls c;
  c.method = settings.options.method;
  c.metric = settings.options.ic.metric;
  c.accuracy = settings.options.ic.accuracy;
  c.error = settings.options.ic.error;
  c.gradients = settings.options.ic.gradients;
  c.neighbor_clamp = settings.options.ic.neighbor_clamp;
  c.max_depth = static_cast<int>(settings.options.max_depth);
  c.exposure = settings.exposure;
  c.visible = panel != nullptr;
  c.docked = settings.panel == PanelMode::Dock;
  // The image's size: the framebuffer, less the docked panel's column.
  auto layout_of = [&](Size2 fb) { return view_layout(fb, panel && c.visible && c.docked, window.content_scale()); };
  ViewLayout layout = layout_of(framebuffer);
  ResizableRenderer renderer(settings.context, scene, layout.image);

  const std::vector<Keyframe> path =
      settings.path.empty() ? std::vector<Keyframe>{Keyframe{home_of(scene), 0, 0}} : settings.path;
  CameraControls controls(path[0].camera, scene_extent(scene).first);

  // The scene camera keeps its fov; keyframes set its position and frame, the renderer's size its
  // resolution. Until the camera moves, a run without a path renders the scene's camera itself,
  // not its look-at (whose direction would differ by rounding): the same pixels as `icvk render`.
  const uint64_t home_version = controls.version();
  auto submit = [&] {
    const Size2 size = renderer.size();
    ViewJob job;
    const bool scene_camera = settings.path.empty() && controls.version() == home_version;
    job.camera = scene_camera ? scene.camera : to_camera(controls.look_at(), scene.camera);
    job.camera.width = size.width, job.camera.height = size.height;
    job.options = job_options(settings.options, c);
    job.options.width = size.width, job.options.height = size.height;
    job.frame_budget_ms = settings.frame_budget_ms >= 0.0 ? settings.frame_budget_ms
                                                          : renderer.current().default_frame_budget_ms();
    return renderer.submit(job);
  };
  uint64_t job = submit();
  Clock::time_point job_start = Clock::now();
  uint64_t camera_version = controls.version();

  ShownImage shown;
  DisplayImage display;
  display.width = layout.image.width, display.height = layout.image.height;
  display.pixels.assign(size_t{display.width} * display.height * 4, 0);
  ViewMode shown_mode = c.mode;
  float shown_exposure = c.exposure;
  std::vector<double> frame_ms;
  std::vector<KeyframeStats> keys(path.size());
  nlohmann::json frames_json = nlohmann::json::array();
  size_t key = 0;
  bool save_png = false, save_exr = false;
  uint32_t saved = 0;
  Clock::time_point last = Clock::now(), last_present = last;
  int shown_level = 0;
  std::optional<PixelRecords> inspected;  // the clicked pixel's records

  // A scripted keyframe with a size resizes the window as a user would; it counts no frames until
  // the window has that size and the render is of it (the same path as a drag, debounce included).
  std::optional<Size2> awaited_size;
  Clock::time_point awaited_since;
  auto enter_keyframe = [&](size_t k) {
    if (k > 0) controls.set(path[k].camera);  // the first is the controls' home, already rendering
    if (path[k].width == 0) return;
    awaited_size = Size2{path[k].width, path[k].height};
    awaited_since = Clock::now();
    window.set_size(*awaited_size);
  };
  enter_keyframe(0);

  while (!window.should_close()) {
    const Clock::time_point frame_start = Clock::now();
    const double budget = k_frame_s - ms_between(last, frame_start) / 1000.0;
    FrameInput in = window.poll(std::max(budget, 0.0));
    const Clock::time_point now = Clock::now();
    const double poll_ms = ms_between(frame_start, now);
    const float dt = static_cast<float>(ms_between(last, now) / 1000.0);
    last = now;
    renderer.current().check();
    framebuffer = window.framebuffer_size();
    if (framebuffer.empty()) continue;  // minimized: nothing to present; the render goes on
    presenter.resize(framebuffer);
    if (panel && window.content_scale() != panel_scale) {
      panel_scale = window.content_scale();
      panel->set_scale(panel_scale);
    }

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
        else if (k == GLFW_KEY_TAB) c.visible = panel && !c.visible;
        else if (k == GLFW_KEY_F2) c.docked = !c.docked;
      }
    }

    c.exposure = std::clamp(c.exposure, -k_max_exposure, k_max_exposure);

    // The render's size follows the layout once it has settled; the new renderer gets the job at
    // once, before this frame looks at images, so no image of the old size passes for the job's.
    layout = layout_of(framebuffer);
    if (renderer.want(layout.image, now)) {
      job = submit();
      job_start = now;
      camera_version = controls.version();
    }
    if (awaited_size && window.size() == *awaited_size && renderer.settled()) awaited_size.reset();
    if (awaited_size && now - awaited_since > std::chrono::seconds(20))
      throw std::runtime_error("the window system did not resize the window to " + std::to_string(awaited_size->width) +
                               "x" + std::to_string(awaited_size->height) + " (keyframe " + std::to_string(key) + ")");

    // The image: the newest snapshot, re-encoded only when it, the mode or the exposure changed.
    // Until a new renderer's first image, the old renderer's stays (another size: the presenter
    // copies it to the top-left and clears the rest).
    const ShownImage snap = renderer.snapshot();
    const bool news = snap.snapshot != shown.snapshot || c.mode != shown_mode || c.exposure != shown_exposure ||
                      c.overlay_level != shown_level || any_input(in) || awaited_size;
    // (A scripted run counts frames: once its keyframe's image is final it presents every frame.)
    const bool counting_done = scripted && shown.snapshot && shown.job == job && shown.snapshot->complete;
    if (!news && !counting_done && !save_png && !save_exr && ms_between(last_present, now) < k_idle_present_ms)
      continue;
    last_present = now;
    const Clock::time_point encode_start = Clock::now();
    if (snap.snapshot && (snap.snapshot != shown.snapshot || c.mode != shown_mode || c.exposure != shown_exposure ||
                          c.overlay_level != shown_level)) {
      const RenderResult* r = &snap.snapshot->result;
      RenderResult one_level;  // the overlay of one level alone (the panel's level slider)
      if (c.mode == ViewMode::Records && c.overlay_level > 0 && !r->ic_records.empty()) {
        one_level = *r;
        one_level.ic_overlay = level_overlay(*snap.snapshot, static_cast<uint32_t>(c.overlay_level - 1));
        r = &one_level;
      }
      display = display_image(*r, c.mode, c.exposure, settings.reference, presenter.bgra());
      shown = snap, shown_mode = c.mode, shown_exposure = c.exposure, shown_level = c.overlay_level;
      if (inspected) inspected = pixel_records(*shown.snapshot, inspected->x, inspected->y);
    }
    // A click on the image: the records at that pixel (window coordinates to framebuffer pixels;
    // the image sits at the framebuffer's top-left, docked or not).
    if (in.clicked && mouse_free && shown.snapshot) {
      const Size2 win = window.size();
      const double sx = win.width > 0 ? double(framebuffer.width) / double(win.width) : 1.0;
      const double sy = win.height > 0 ? double(framebuffer.height) / double(win.height) : 1.0;
      const double px = in.click_x * sx, py = in.click_y * sy;
      if (px >= 0.0 && py >= 0.0 && px < double(shown.snapshot->result.width) && py < double(shown.snapshot->result.height))
        inspected = pixel_records(*shown.snapshot, static_cast<uint32_t>(px), static_cast<uint32_t>(py));
    }
    if (scripted && settings.inspect && shown.snapshot && (!inspected || inspected->snapshot != shown.snapshot.get()))
      inspected = pixel_records(*shown.snapshot, settings.inspect->first, settings.inspect->second);
    const bool counting = !awaited_size;  // a scripted keyframe's frames count at its size only
    const bool current_done = shown.snapshot && shown.job == job && shown.snapshot->complete;
    if (scripted && counting && shown.snapshot && shown.job == job && keys[key].first_image_ms < 0.0)
      keys[key].first_image_ms = shown.snapshot->job_ms;
    const ViewSnapshot* current = shown.snapshot && shown.job == job ? shown.snapshot.get() : nullptr;
    if (scripted && counting && current && current->levels_done > 0 && keys[key].first_level_ms < 0.0)
      keys[key].first_level_ms = current->job_ms;

    bool settings_changed = false;
    if (panel) {
      PanelFigures f;
      f.frame_ms = frame_ms.empty() ? 0.0 : frame_ms.back();
      double sum = 0.0;
      for (double m : frame_ms) sum += m;
      f.frame_ms_mean = frame_ms.empty() ? 0.0 : sum / static_cast<double>(frame_ms.size());
      f.status = renderer.current().status();
      f.progress = renderer.current().progress();
      f.pixel = inspected ? &*inspected : nullptr;
      f.device = renderer.current().device_name();
      f.note = display.note;
      f.snapshot = shown.snapshot.get();
      f.image = renderer.size();
      f.layout = layout;
      f.framebuffer = framebuffer;
      settings_changed = panel->build(c, f);
    }

    // Scripted: the last frame of the last keyframe is read back.
    const bool final_frame = scripted && counting && key + 1 == path.size() && current_done &&
                             keys[key].frames + 1 >= settings.frames;
    // With --level-screenshots, each frame that first shows a new level of the build (before the
    // build is done) is read back too.
    const bool new_level = scripted && counting && current && current->levels_done > keys[key].last_level_seen;
    const bool save_level = new_level && !settings.level_screenshots.empty() && current->levels_done < current->levels;
    std::vector<uint8_t> shot;
    const bool read_back = final_frame || save_png || save_level;
    const Clock::time_point present_start = Clock::now();
    const double encode_ms = ms_between(encode_start, present_start);
    const auto overlay = [&](VkCommandBuffer cmd) {
      if (panel) panel->draw(cmd);
    };
    presenter.frame(display.pixels, {display.width, display.height}, overlay, read_back ? &shot : nullptr);
    const bool presented = !shot.empty();  // a frame skipped (out of date surface) reads nothing back
    const Clock::time_point frame_end = Clock::now();
    const double ms = ms_between(frame_start, frame_end);
    frame_ms.push_back(ms);
    // poll: waiting for events (the 60 fps cap); encode: the image and the panel; present: the
    // copy, the overlay pass, the fence and vkQueuePresentKHR.
    frames_json.push_back({{"frame", frame_ms.size() - 1}, {"ms", ms}, {"poll_ms", poll_ms}, {"encode_ms", encode_ms},
                           {"present_ms", ms_between(present_start, frame_end)}, {"keyframe", key}, {"job", job},
                           {"width", display.width}, {"height", display.height},
                           {"samples", shown.snapshot ? shown.snapshot->result.samples_done : 0u},
                           {"records", shown.snapshot ? shown.snapshot->result.ic.records : 0u}, {"complete", current_done},
                           {"stage", shown.snapshot ? shown.snapshot->stage : ""},
                           {"levels_done", shown.snapshot ? shown.snapshot->levels_done : 0u},
                           {"levels", shown.snapshot ? shown.snapshot->levels : 0u}});
    if (new_level && (presented || !save_level)) {
      keys[key].last_level_seen = current->levels_done;
      keys[key].level_frames.push_back({{"level", current->levels_done}, {"levels", current->levels},
                                        {"frame", frame_ms.size() - 1}, {"records", current->result.ic.records},
                                        {"job_ms", current->job_ms}, {"complete", current->complete}});
      if (save_level) {
        const std::string name = settings.level_screenshots.string() + "-key" + std::to_string(key) + "-level" +
                                 std::to_string(current->levels_done) + ".png";
        write_png8(name, presenter.extent().width, presenter.extent().height, shot);
      }
    }

    if (save_png && !final_frame && presented) {
      const std::string name = "view-" + scene.name + "-" + std::to_string(saved++) + ".png";
      write_png8(name, presenter.extent().width, presenter.extent().height, shot);
      if (!settings.quiet) std::fprintf(stderr, "icvk view: wrote %s\n", name.c_str());
    }
    if (presented || !save_png) save_png = false;  // a skipped frame's P is tried again
    if (save_exr && shown.snapshot) {
      const std::string name = "view-" + scene.name + "-" + std::to_string(saved++) + ".exr";
      write_exr_of(name, scene, *shown.snapshot);
      if (!settings.quiet) std::fprintf(stderr, "icvk view: wrote %s\n", name.c_str());
    }
    save_exr = false;

    // --advance-at-level: the next keyframe as soon as this one shows that level (a camera move
    // during the build, which cancels it).
    const bool advance = scripted && counting && settings.advance_at_level > 0 && key + 1 < path.size() && current &&
                         !current->complete && current->levels_done >= settings.advance_at_level;
    if (advance) {
      ++keys[key].frames;
      keys[key].advanced = true;
      keys[key].final = shown.snapshot;
      enter_keyframe(++key);
    } else if (scripted && counting) {
      ++keys[key].frames;
      if (current_done && keys[key].frames >= settings.frames) {
        if (final_frame && presented) {
          keys[key].final = shown.snapshot;
          if (!settings.screenshot.empty())
            write_png8(settings.screenshot, presenter.extent().width, presenter.extent().height, shot);
          break;
        }
        if (key + 1 < path.size()) {
          keys[key].final = shown.snapshot;
          enter_keyframe(++key);
        }
      }
    }
    // A camera move waits for the running job's first image (at most k_max_move_defer_ms): on
    // lavapipe a new view's first image takes ~0.7 s at 512x512, and a drag that restarted the job
    // every frame would never show one. Settings changes go at once.
    const bool moved = controls.version() != camera_version;
    const bool job_shown = shown.snapshot && shown.job == job;
    if (settings_changed || (moved && (job_shown || ms_between(job_start, Clock::now()) > k_max_move_defer_ms))) {
      job = submit();
      job_start = Clock::now();
      camera_version = controls.version();
    }
  }

  // Figures: per keyframe and frame times (scripted runs print them; the tests read the JSON).
  nlohmann::json keys_json = nlohmann::json::array();
  for (size_t k = 0; k < keys.size(); ++k) {
    nlohmann::json j = {{"index", k}, {"frames", keys[k].frames}, {"first_image_ms", keys[k].first_image_ms},
                        {"first_level_ms", keys[k].first_level_ms}, {"advanced", keys[k].advanced},
                        {"level_frames", keys[k].level_frames}};
    if (const ViewSnapshot* s = keys[k].final.get()) {
      const IcStats& ic = s->result.ic;
      j.update({{"width", s->result.width}, {"height", s->result.height}, {"samples", s->result.samples_done},
                {"job_ms", s->job_ms}, {"records", ic.records}, {"complete", s->complete},
                {"levels_done", s->levels_done}, {"levels", s->levels},
                {"initial_records", ic.initial_records}, {"new_records", ic.records - ic.initial_records},
                {"fallback_pixels", ic.fallback_pixels}, {"passes", passes_json(s->result.passes)}});
      if (scripted && !settings.quiet)
        std::printf("keyframe %zu: %ux%u, %u spp, %u records (%u kept, %u new), done in %.0f ms\n", k, s->result.width,
                    s->result.height, s->result.samples_done, ic.records, ic.initial_records,
                    ic.records - ic.initial_records, s->job_ms);
    }
    keys_json.push_back(j);
  }
  double sum = 0.0;
  for (double m : frame_ms) sum += m;
  const double mean = frame_ms.empty() ? 0.0 : sum / static_cast<double>(frame_ms.size());
  if (scripted && !settings.quiet)
    std::printf("frames %zu: mean %.1f ms, median %.1f ms, 95th percentile %.1f ms, max %.1f ms\n", frame_ms.size(), mean,
                percentile(frame_ms, 0.5), percentile(frame_ms, 0.95), percentile(frame_ms, 1.0));
  // Each new renderer of another size (a resize, or docking the panel): how long it took to make.
  nlohmann::json changes_json = nlohmann::json::array();
  for (const RendererChange& ch : renderer.changes()) {
    changes_json.push_back(
        {{"width", ch.size.width}, {"height", ch.size.height}, {"ms", ch.ms}, {"kept_records", ch.kept_records}});
    if (scripted && !settings.quiet)
      std::printf("renderer re-created for %ux%u in %.0f ms, %u records kept\n", ch.size.width, ch.size.height, ch.ms,
                  ch.kept_records);
  }
  if (!settings.stats_json.empty()) {
    nlohmann::json out = {{"render_device", renderer.current().device_name()},
                          {"present_device", present_ctx.info().name},
                          {"panel", panel ? (c.visible && c.docked ? "dock" : c.visible ? "over" : "hidden") : "off"},
                          {"swapchain", {{"width", presenter.extent().width}, {"height", presenter.extent().height},
                                         {"bgra", presenter.bgra()}, {"recreations", presenter.recreations()}}},
                          {"renderers", changes_json},
                          {"frame_ms", {{"mean", mean}, {"median", percentile(frame_ms, 0.5)},
                                        {"p95", percentile(frame_ms, 0.95)}, {"max", percentile(frame_ms, 1.0)}}},
                          {"keyframes", keys_json},
                          {"inspect", inspect_json(inspected)},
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
