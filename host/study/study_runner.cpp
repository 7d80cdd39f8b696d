#include "study/study_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "io/image_io.h"
#include "methods/renderer.h"
#include "scene/scene_loader.h"
#include "study/reference_render.h"
#include "study/study_analysis.h"
#include "study/study_methods.h"
#include "study/study_report.h"
#include "util/asset_paths.h"
#include "util/interrupt.h"
#include "util/paths.h"
#include "util/progress.h"
#include "util/version.h"

namespace icvk {
namespace {

namespace fs = std::filesystem;

bool all_finite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

double total_gpu_ms(const std::vector<PassTime>& passes) {
  double ms = 0;
  for (const PassTime& p : passes) ms += p.ms;
  return ms;
}

// One render of the sweep, measured against the reference.
struct Measured {
  StudyRun run;
  RenderResult result;
};

// An RGB image against its reference at 8 x 8 pixel blocks (their means); empty below 8 x 8.
ImageMetrics compare_blocks(const std::vector<float>& image, const std::vector<float>& ref, uint32_t w, uint32_t h) {
  if (w < 8 || h < 8) return {};
  const std::vector<float> blocks = block_means(image, w, h, 8), ref_blocks = block_means(ref, w, h, 8);
  return compare_images({&blocks, w / 8, h / 8, 3}, {&ref_blocks, w / 8, h / 8, 3}, nullptr);
}

Measured measure(vk::Context& ctx, vk::PipelineLibrary& pipelines, const Scene& scene, const RenderOptions& o,
                 const StudyMethod& method, const ReferenceImage& ref) {
  Measured m;
  m.result = render_gpu(ctx, pipelines, scene, o, [](uint32_t, uint64_t) { return !interrupt_requested(); });
  const RenderResult& r = m.result;
  if (r.color.empty()) return m;  // interrupted before any pass ran: nothing to measure (the sweep stops)
  StudyRun& run = m.run;
  run.method = method.id;
  run.label = method.label;
  run.family = method.family == StudyFamily::PathTracer ? "pt" : "cache";
  run.spp = r.samples_done;
  run.accuracy = o.method == RenderMethod::IrradianceCache ? double(o.ic.accuracy) : 0.0;
  if (o.method == RenderMethod::IrradianceCache && o.ic.metric == IcMetric::Hessian)
    run.error = r.ic.budget_tries ? double(r.ic.budget_knob) : double(o.ic.error);
  run.records = r.ic.records;
  run.rays = r.rays;
  run.fallback_pixels = r.ic.fallback_pixels;
  run.surface_pixels = r.ic.surface_pixels;
  run.wall_ms = r.wall_ms;
  run.gpu_ms = total_gpu_ms(r.passes);
  run.compile_ms = r.compile_ms;
  run.passes = r.passes;
  run.host_passes = r.host_passes;
  run.finite = all_finite(r.color) && all_finite(r.indirect);
  const ImageRef ref_color{&ref.color, ref.width, ref.height, 3}, ref_indirect{&ref.indirect, ref.width, ref.height, 3};
  run.full = compare_images({&r.color, r.width, r.height, 3}, ref_color, &ref.color_variance);
  run.indirect = compare_images({&r.indirect, r.width, r.height, 3}, ref_indirect, &ref.indirect_variance);
  run.indirect_blocks = compare_blocks(r.indirect, ref.indirect, r.width, r.height);
  // The glossy surfaces' pixels (from the run's own G-buffer, which every run shares), compared as
  // one row of pixels.
  std::vector<float> glossy, glossy_ref, glossy_var;
  for (size_t i = 0; i < r.material.size() && i < size_t{ref.width} * ref.height; ++i) {
    const uint32_t mat = r.material[i];
    if (mat >= scene.materials.size() || scene.materials[mat].type == MaterialType::diffuse) continue;
    for (int c = 0; c < 3; ++c) {
      glossy.push_back(r.color[3 * i + c]);
      glossy_ref.push_back(ref.color[3 * i + c]);
      if (!ref.color_variance.empty()) glossy_var.push_back(ref.color_variance[3 * i + c]);
    }
  }
  if (!glossy.empty()) {
    const uint32_t n = static_cast<uint32_t>(glossy.size() / 3);
    run.glossy = compare_images({&glossy, n, 1, 3}, {&glossy_ref, n, 1, 3}, glossy_var.empty() ? nullptr : &glossy_var);
  }
  // Scenes with media: the light they scatter to the camera (issue #18's target part).
  if (!r.volume.empty() && r.volume.size() == ref.volume.size()) {
    run.finite = run.finite && all_finite(r.volume);
    run.volume = compare_images({&r.volume, r.width, r.height, 3}, {&ref.volume, ref.width, ref.height, 3}, nullptr);
    // And at 8-pixel blocks (issue #18's second target).
    run.volume_blocks = compare_blocks(r.volume, ref.volume, r.width, r.height);
    run.volume_records = r.ic.volume_records;
    run.volume_bytes = r.ic.volume_record_bytes + r.ic.volume_lookup_bytes;
  }
  return m;
}

// The window of `size` whose squared error against the reference is largest (stride size/2).
Crop worst_window(const std::vector<float>& image, const ReferenceImage& ref, uint32_t size) {
  Crop best{0, 0, size, size};
  double best_err = -1;
  const uint32_t stride = std::max(1u, size / 2);
  for (uint32_t y = 0; y + size <= ref.height; y += stride)
    for (uint32_t x = 0; x + size <= ref.width; x += stride) {
      double e = 0;
      for (uint32_t j = y; j < y + size; ++j)
        for (uint32_t i = x; i < x + size; ++i)
          for (int c = 0; c < 3; ++c) {
            const size_t k = (size_t(j) * ref.width + i) * 3 + c;
            const double d = double(image[k]) - double(ref.color[k]);
            e += d * d;
          }
      if (e > best_err) best_err = e, best = {x, y, size, size};
    }
  return best;
}

std::vector<float> crop_rgb(const std::vector<float>& image, uint32_t width, const Crop& c) {
  std::vector<float> out(size_t(c.width) * c.height * 3);
  for (uint32_t y = 0; y < c.height; ++y)
    std::copy_n(&image[((size_t(c.y) + y) * width + c.x) * 3], size_t(c.width) * 3, &out[size_t(y) * c.width * 3]);
  return out;
}

std::string crop_text(const Crop& c) {
  return std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.width) + "," + std::to_string(c.height);
}

// The reference lives in the user cache (references/), so every study of the same scene and
// settings reuses it; without a cache directory, in the study's own directory.
fs::path reference_path(const StudySettings& settings, const std::string& slug, const Scene& scene,
                        const RenderOptions& base) {
  fs::path dir = user_cache_dir();
  dir = dir.empty() ? settings.out / "references" : dir / "references";
  fs::create_directories(dir);
  return dir / (slug + "-" + hex_key(scene_render_key(scene, base)) + ".exr");
}

// The runs of one scene, in order: the path tracer's spp ladder, then per cache method its accuracy
// ladder and record budgets (hard cases: the path tracer's three largest and the headline method).
struct PlannedRun {
  const StudyMethod* method;
  std::string knob;
  double value;
};

std::vector<PlannedRun> plan(const StudyLadders& ladders, bool hard, const std::vector<std::string>& only, bool glossy,
                             bool media) {
  std::vector<PlannedRun> runs;
  for (const StudyMethod& m : study_methods()) {
    if (!only.empty() && std::find(only.begin(), only.end(), m.id) == only.end()) continue;
    if (m.glossy_only && !glossy) continue;  // on a diffuse scene the same runs as another method
    // With media the volume records are the one cache method (docs/media.md); without, they are not.
    if (m.family == StudyFamily::Cache && media != m.media_only) continue;
    if (hard && m.family == StudyFamily::Cache && !m.headline && !m.media_only) continue;
    if (m.family == StudyFamily::PathTracer) {
      std::vector<uint32_t> spp = ladders.spp;
      if (hard && spp.size() > 3) spp.erase(spp.begin(), spp.end() - 3);
      for (uint32_t s : spp) runs.push_back({&m, "spp", double(s)});
      continue;
    }
    if (hard) {
      runs.push_back({&m, "accuracy", double(IcSettings{}.accuracy)});
      continue;
    }
    if (m.hessian)
      for (float e : ladders.errors) runs.push_back({&m, "error", double(e)});
    else
      for (float a : ladders.accuracies) runs.push_back({&m, "accuracy", double(a)});
    if (m.budgets)
      for (uint32_t b : ladders.budgets) runs.push_back({&m, "budget", double(b)});
  }
  return runs;
}

void write_png_file(const fs::path& dir, const std::string& rel, uint32_t w, uint32_t h, const std::vector<float>& rgb) {
  fs::create_directories((dir / rel).parent_path());
  write_png(dir / rel, w, h, rgb);
}

}  // namespace

std::vector<StudySceneSpec> hard_case_specs() {
  fs::path manifest;
  for (const fs::path& dir : scene_search_dirs())
    if (fs::exists(dir / "hard" / "cases.json")) {
      manifest = dir / "hard" / "cases.json";
      break;
    }
  if (manifest.empty()) throw std::runtime_error("no hard/cases.json in the scene directories (assets/scenes/hard/)");
  std::ifstream in(manifest);
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(manifest.string() + ": " + e.what());
  }
  const nlohmann::json& cases = j.is_array() ? j : j.value("cases", nlohmann::json::array());
  std::vector<StudySceneSpec> specs;
  for (const nlohmann::json& c : cases) {
    StudySceneSpec s;
    s.file = manifest.parent_path() / c.at("scene").get<std::string>();
    s.name = "hard/" + c.value("name", s.file.stem().string());
    s.what = c.value("what", std::string());
    if (c.contains("resolution")) {
      s.width = c["resolution"].at(0).get<uint32_t>();
      s.height = c["resolution"].at(1).get<uint32_t>();
    }
    s.hard = true;
    specs.push_back(std::move(s));
  }
  return specs;
}

StudyResults run_study(vk::Context& ctx, vk::PipelineLibrary& pipelines, const std::vector<StudySceneSpec>& specs,
                       const StudySettings& settings) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  StudyResults results;
  results.device = ctx.info().name;
  results.version = version();
  results.command = settings.command;
  results.quick = settings.quick;
  const StudyLadders& ladders = settings.ladders;
  const uint32_t default_side = settings.quick ? 256 : 512;

  size_t total_runs = 0;
  for (const StudySceneSpec& s : specs) {
    const SceneFeatures f = scene_features(load_scene(s.file));
    total_runs += plan(ladders, s.hard, settings.methods, f.has_glossy(), f.has_media()).size();
  }
  Progress progress("study", std::max<size_t>(total_runs, 1), "runs", settings.quiet);
  size_t done_runs = 0;
  bool first_scene = true;

  for (const StudySceneSpec& spec : specs) {
    if (interrupt_requested()) break;
    Scene scene = load_scene(spec.file);
    RenderOptions base = default_render_options(scene);
    base.width = spec.width ? spec.width : settings.width ? settings.width : default_side;
    base.height = spec.height ? spec.height : settings.height ? settings.height : default_side;
    base.pixel_centres = settings.reference.pixel_centres;
    if (scene.camera_framed) scene.camera = framed_camera(scene, base.width, base.height);
    StudyScene out;
    out.name = spec.name;
    out.file = spec.file.string();
    out.what = spec.what;
    out.width = base.width;
    out.height = base.height;
    const std::string slug = study_slug(spec.name);
    // The caches' direct pass: --cache-spp, else the renderer's default for this scene.
    const uint32_t cache_spp = ladders.cache_direct_spp ? ladders.cache_direct_spp : ic_default_direct_spp(scene);

    // A cheap render per method (of `family`), twice: the first compiles the method's pipelines at
    // their first dispatches, the second is warm; the difference is the cold start's cost. At the
    // study's own size, so buffers and pipelines are as the sweep will use them.
    auto cold_start = [&](StudyFamily family) {
      for (const StudyMethod& m : study_methods()) {
        if (m.glossy_only && !scene_features(scene).has_glossy()) continue;
        if (m.family == StudyFamily::Cache && scene_features(scene).has_media() != m.media_only) continue;
        if (m.family != family || (!settings.methods.empty() && std::find(settings.methods.begin(),
                                                                           settings.methods.end(), m.id) ==
                                                                     settings.methods.end()))
          continue;
        RenderOptions o = base;
        m.configure(o);
        o.spp = m.family == StudyFamily::Cache ? cache_spp : 1;
        o.ic.accuracy = 1.0f;  // few records
        const double cold = render_gpu(ctx, pipelines, scene, o).wall_ms;
        const double warm = render_gpu(ctx, pipelines, scene, o).wall_ms;
        results.cold_compile_ms.emplace_back(m.id, std::max(0.0, cold - warm));
      }
    };
    if (first_scene) cold_start(StudyFamily::PathTracer);

    // The reference.
    const fs::path ref_file = reference_path(settings, slug, scene, base);
    bool reused = false;
    std::string why_not;
    Progress ref_progress("reference " + spec.name, settings.reference.spp.value_or(settings.reference.max_spp),
                          "spp", settings.quiet);
    const ReferenceImage ref = load_or_render_reference(
        ctx, pipelines, scene, base, settings.reference, ref_file, reused, why_not, [&](uint32_t done, uint64_t) {
          ref_progress.update(done);
          return !interrupt_requested();
        });
    ref_progress.finish();
    if (!settings.quiet && !why_not.empty() && !reused)
      std::cerr << "study: a new reference for " << spec.name << ": the one on disk does not fit: " << why_not << "\n";
    if (interrupt_requested()) break;
    out.reference = {ref_file.string(), ref.spp, ref.rel_std_error, ref.wall_ms, reused, "images/" + slug + "/reference.png",
                     "images/" + slug + "/reference-indirect.png"};
    write_png_file(settings.out, out.reference.image, ref.width, ref.height, ref.color);
    write_png_file(settings.out, out.reference.indirect_image, ref.width, ref.height, ref.indirect);

    // Cold start of the caches, after the reference (so that the sweep's first run finds the
    // machine as the later ones do); the path tracer's was measured before the reference.
    if (first_scene) cold_start(StudyFamily::Cache);
    first_scene = false;

    // The sweep; the images of the runs the report shows are kept.
    std::vector<RenderResult> kept_pt;  // by spp ladder index
    RenderResult headline_result;
    double headline_distance = 1e300;
    size_t headline_index = SIZE_MAX;
    std::vector<std::pair<float, uint64_t>> tried;  // (a, records) of the current method
    std::string tried_method;
    for (const PlannedRun& p :
         plan(ladders, spec.hard, settings.methods, scene_features(scene).has_glossy(), scene_features(scene).has_media())) {
      if (interrupt_requested()) break;
      RenderOptions o = base;
      o.seed = 1 + uint32_t(out.runs.size());
      p.method->configure(o);
      if (p.method->id != tried_method) tried.clear(), tried_method = p.method->id;
      Measured m;
      if (p.knob == "spp") {
        o.spp = uint32_t(p.value);
        m = measure(ctx, pipelines, scene, o, *p.method, ref);
      } else {
        o.spp = cache_spp;
        if (p.knob == "accuracy" || p.knob == "error") {
          (p.knob == "error" ? o.ic.error : o.ic.accuracy) = float(p.value);
          m = measure(ctx, pipelines, scene, o, *p.method, ref);
        } else if (p.method->hessian) {
          // The Hessian methods' budget: the cache's own record-budget mode (eps searched within the
          // build, rays traced once per site), so one render; its time includes the search.
          o.ic.target_records = uint32_t(p.value);
          m = measure(ctx, pipelines, scene, o, *p.method, ref);
          m.run.budget = o.ic.target_records;
        } else {
          // A record budget: the accuracy is searched for (at most three renders); the run kept is
          // the one nearest the budget, and it says how many records it made.
          const uint32_t budget = uint32_t(p.value);
          for (int attempt = 0; attempt < 3; ++attempt) {
            o.ic.accuracy = accuracy_for_budget(tried, budget);
            Measured t = measure(ctx, pipelines, scene, o, *p.method, ref);
            tried.emplace_back(o.ic.accuracy, t.run.records);
            const double off = std::fabs(double(t.run.records) - budget) / budget;
            if (attempt == 0 || off < std::fabs(double(m.run.records) - budget) / budget) m = std::move(t);
            if (off <= 0.05 || interrupt_requested()) break;
          }
          m.run.budget = budget;
        }
        if (p.knob == "accuracy") tried.emplace_back(o.ic.accuracy, m.run.records);
      }
      if (m.result.color.empty()) break;  // interrupted before the run's first pass
      m.run.knob = p.knob;
      m.run.knob_value = p.value;
      // The headline run: the headline method at the accuracy nearest the default (0.4).
      if (p.method->headline && p.knob == "accuracy") {
        const double d = std::fabs(std::log(p.value / double(IcSettings{}.accuracy)));
        if (d < headline_distance) {
          headline_distance = d;
          headline_index = out.runs.size();
          headline_result = m.result;
        }
      }
      if (p.knob == "spp") kept_pt.push_back(m.result);
      out.runs.push_back(std::move(m.run));
      progress.update(++done_runs);
    }

    // Images: the headline cache run and the path tracer run nearest it in time, with heatmaps and
    // crops (the window where the cache errs most, and the centre).
    StudyRun* head = headline_index < out.runs.size() ? &out.runs[headline_index] : nullptr;
    if (head) head->headline = true;
    if (head && !kept_pt.empty()) {
      size_t pt_index = 0, k = 0;
      double best = 1e300;
      for (size_t i = 0; i < out.runs.size(); ++i) {
        if (out.runs[i].family != "pt") continue;
        const double d = std::fabs(std::log(out.runs[i].wall_ms / head->wall_ms));
        if (d < best) best = d, pt_index = i;
      }
      for (size_t i = 0; i < out.runs.size(); ++i) {
        if (out.runs[i].family != "pt") continue;
        if (i == pt_index) break;
        ++k;
      }
      const RenderResult& pt = kept_pt[std::min(k, kept_pt.size() - 1)];
      const ImageRef ref_img{&ref.color, ref.width, ref.height, 3};
      using Shown = std::pair<StudyRun*, const RenderResult*>;
      for (auto [run, img] : {Shown{&out.runs[pt_index], &pt}, Shown{head, &headline_result}}) {
        run->image = "images/" + slug + "/" + run->method + ".png";
        run->heatmap = "images/" + slug + "/" + run->method + "-error.png";
        write_png_file(settings.out, run->image, img->width, img->height, img->color);
        write_png_file(settings.out, run->heatmap, img->width, img->height,
                       error_heatmap(ImageRef{&img->color, img->width, img->height, 3}, ref_img, 0.5));
      }
      const uint32_t side = std::max(8u, std::min(ref.width, ref.height) / 4);
      const Crop worst = worst_window(headline_result.color, ref, side);
      const Crop centre{(ref.width - side) / 2, (ref.height - side) / 2, side, side};
      int index = 0;
      for (const Crop& c : {worst, centre}) {
        const std::string where = (index == 0 ? "worst cache window " : "centre ") + crop_text(c);
        out.crops.push_back(crop_text(c));
        for (auto [label, img] : {std::pair<std::string, const std::vector<float>*>{"reference", &ref.color},
                                  {"pt", &pt.color}, {head->method, &headline_result.color}}) {
          const std::string rel = "images/" + slug + "/crop" + std::to_string(index) + "-" + label + ".png";
          write_png_file(settings.out, rel, c.width, c.height, crop_rgb(*img, ref.width, c));
          out.crop_images.push_back(where + ": " + label + "|" + rel);
        }
        ++index;
      }
    }
    analyse_study_scene(out);
    results.scenes.push_back(std::move(out));
  }
  progress.finish();
  results.total_s = std::chrono::duration<double>(Clock::now() - start).count();
  return results;
}

}  // namespace icvk
