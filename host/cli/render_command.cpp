// `icvk render`: loads a scene, renders it on the GPU (or the CPU reference), writes an EXR with
// AOV layers or a tone-mapped PNG, and optionally prints or saves statistics. Ctrl-C stops after
// the current sample and still writes the partial image (exit code 130).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "cache_reuse.h"
#include "cli_parsing.h"
#include "commands.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "methods/render_methods.h"
#include "methods/renderer.h"
#include "render/cpu_renderer.h"
#include "scene/scene_loader.h"
#include "util/asset_paths.h"
#include "util/fault.h"
#include "util/interrupt.h"
#include "util/progress.h"
#include "util/version.h"
#include "vk/pipeline.h"

namespace icvk::cli {
namespace {

namespace fs = std::filesystem;

constexpr double k_max_exposure = 64.0;

const char* method_name(RenderMethod m) { return method_info(m).name; }

IcSettings ic_settings(const RenderCliOptions& cli) {
  if (cli.ic.error && cli.ic.target_records && cli.ic.metric == IcMetric::Hessian)
    std::fprintf(stderr, "icvk: --ic-records searches the error threshold itself; --ic-error is not used\n");
  return ic_settings_from(cli.ic);
}

// CLI::Range lets NaN through; the exposure must be a finite number of stops.
const CLI::Validator k_exposure_check(
    [](std::string& s) -> std::string {
      double v = 0.0;
      if (CLI::detail::lexical_cast(s, v) && std::isfinite(v) && std::fabs(v) <= k_max_exposure) return {};
      return "exposure '" + s + "' is not a number in [-64, 64]";
    },
    "EV", "exposure");

enum class OutputFormat { Exr, Png };

OutputFormat output_format(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".exr") return OutputFormat::Exr;
  if (ext == ".png") return OutputFormat::Png;
  throw std::runtime_error(path.string() + ": unknown output format '" + path.extension().string() +
                           "' (expected .exr or .png)");
}

RenderOptions render_options(const Scene& scene, const RenderCliOptions& cli) {
  RenderOptions o = default_render_options(scene);
  if (!cli.method.empty()) o.method = parse_method(cli.method);
  if (cli.spp) o.spp = *cli.spp;
  if (cli.seed) o.seed = *cli.seed;
  if (cli.max_depth) o.max_depth = *cli.max_depth;
  if (cli.rr_start_depth) o.rr_start_depth = *cli.rr_start_depth;
  if (!cli.resolution.empty()) std::tie(o.width, o.height) = *parse_resolution(cli.resolution);
  o.pixel_centres = cli.pixel_centres;
  if (o.method == RenderMethod::IrradianceCache) {
    if (!cli.spp) o.spp = std::min(o.spp, ic_default_direct_spp(scene));
    o.ic = ic_settings(cli);
  }
  return o;
}

// Gather rays per record this render made: records loaded with --cache-in traced none here.
double rays_per_new_record(const IcStats& s) {
  const uint32_t made = s.records - std::min(s.records, s.initial_records);
  return made ? double(s.gather_rays) / made : 0.0;
}

double mrays_per_s(uint64_t rays, double ms) { return ms > 0.0 ? static_cast<double>(rays) / (ms * 1e3) : 0.0; }

// Runs the render with a progress bar; `run` calls the renderer with the progress callback.
RenderResult with_progress(const GlobalOptions& global, const RenderOptions& options,
                           const std::function<RenderResult(const RenderProgress&)>& run) {
  Progress progress("render", options.spp, "spp", global.quiet);
  const auto start = std::chrono::steady_clock::now();
  const RenderProgress on_progress = [&](uint32_t samples_done, uint64_t rays) {
    const std::chrono::duration<double, std::milli> elapsed = std::chrono::steady_clock::now() - start;
    char rate[48];
    std::snprintf(rate, sizeof rate, "%.2f Mrays/s", mrays_per_s(rays, elapsed.count()));
    progress.update(samples_done, rate);
    return !interrupt_requested();
  };
  RenderResult result = run(on_progress);
  progress.finish();
  return result;
}

RenderResult render(const GlobalOptions& global, const RenderCliOptions& cli, const Scene& scene,
                    const RenderOptions& options) {
  if (cli.backend == "cpu") {
    if (!method_info(options.method).cpu_backend)
      throw std::runtime_error(std::string("--method ") + method_name(options.method) +
                               " runs on the GPU only (--backend cpu renders " + method_list(MethodSet::CpuBackend) + ")");
    return with_progress(global, options, [&](const RenderProgress& p) { return render_cpu(scene, options, p); });
  }
  // The device first: a bad --device fails before a progress bar is drawn.
  vk::Context ctx(context_options(global));
  vk::PipelineLibrary pipelines(ctx);
  if (!method_info(options.method).render_cache)
    return with_progress(global, options,
                         [&](const RenderProgress& p) { return render_gpu(ctx, pipelines, scene, options, p); });
  // The cache: the direct pass's bar, then one for the record build, level by level.
  std::unique_ptr<Progress> build;
  const auto start = std::chrono::steady_clock::now();
  const CacheProgress on_build = [&](uint32_t level, uint32_t levels, uint32_t records, uint64_t rays) {
    if (!build) build = std::make_unique<Progress>("ic records", levels, "levels", global.quiet);
    const std::chrono::duration<double, std::milli> elapsed = std::chrono::steady_clock::now() - start;
    char text[80];
    std::snprintf(text, sizeof text, "%u records  %.2f Mrays/s", records, mrays_per_s(rays, elapsed.count()));
    build->update(level, text);
    return !interrupt_requested();
  };
  RenderResult r = with_progress(global, options, [&](const RenderProgress& p) {
    return render_gpu(ctx, pipelines, scene, options, p, on_build);
  });
  if (build) build->finish();
  return r;
}

void write_image(const fs::path& path, OutputFormat format, const Scene& scene, const RenderOptions& options,
                 const RenderResult& r, float exposure, const std::string& png_layer) {
  if (format == OutputFormat::Png) {
    const std::vector<float>* rgb = &r.color;
    if (png_layer == "records") rgb = &r.ic_overlay;
    if (png_layer == "indirect") rgb = &r.indirect;
    if (png_layer == "volume") rgb = &r.volume;
    if (rgb->size() != size_t{3} * r.width * r.height)
      throw std::runtime_error("--png-layer " + png_layer +
                               ": this render has no such layer (records: --method ic; volume: a scene with media)");
    write_png(path, r.width, r.height, *rgb, exposure);
    return;
  }
  LayeredImage image;
  image.width = r.width;
  image.height = r.height;
  image.layers = {{"", 3, r.color},         {"albedo", 3, r.albedo}, {"normal", 3, r.normal},
                  {"depth", 1, r.depth},    {"direct", 3, r.direct}, {"indirect", 3, r.indirect}};
  if (!r.volume.empty()) image.layers.push_back({"volume", 3, r.volume});
  // (A scene with media under ic has volume records, and the path-traced surfaces no E.)
  if (options.method == RenderMethod::IrradianceCache && !r.ic_irradiance.empty()) {
    image.layers.push_back({"irradiance", 3, r.ic_irradiance});
    image.layers.push_back({"coverage", 1, r.ic_coverage});
    image.layers.push_back({"records", 3, r.ic_overlay});
  }
  image.attributes = {{"icvk.version", std::string(version())},
                      {"icvk.scene", scene.source.string()},
                      {"icvk.method", method_name(options.method)},
                      {"icvk.spp", std::to_string(r.samples_done)},
                      {"icvk.seed", std::to_string(options.seed)},
                      {"icvk.max_depth", std::to_string(effective_max_depth(options))},
                      {"icvk.rr_start_depth", std::to_string(options.rr_start_depth)},
                      {"icvk.device", r.device},
                      {"icvk.resolution", std::to_string(r.width) + "x" + std::to_string(r.height)}};
  if (options.method == RenderMethod::IrradianceCache) {
    image.attributes.merge(ic_attributes(ic_reported_settings(options.ic, r.ic)));
    image.attributes["icvk.ic.records"] = std::to_string(r.ic.records);
    if (r.ic.volume_records > 0) image.attributes["icvk.ic.volume_records"] = std::to_string(r.ic.volume_records);
  }
  write_exr(path, image);
}

// A settings field as a JSON value: numbers and bools as they are, enums by name.
template <class T>
nlohmann::json json_value(T v) {
  if constexpr (std::is_enum_v<T>)
    return ic_enum_name(v);
  else
    return v;
}

double gpu_ms(const RenderResult& r) {
  double ms = 0.0;
  for (const PassTime& p : r.passes) ms += p.ms;
  return ms;
}

// A material's name for the stats ("material 3" when it has none).
std::string material_name(const Scene& scene, uint32_t m) {
  return m < scene.materials.size() && !scene.materials[m].name.empty() ? scene.materials[m].name
                                                                         : "material " + std::to_string(m);
}

// A scene with media under ic: volumetric radiance records (docs/media.md), surfaces path-traced.
void print_volume_stats(const RenderOptions& options, const RenderResult& r) {
  const IcStats& st = r.ic;
  std::printf("cache        volumetric radiance records, a = %g, %u samples per record, gradients (with the interior "
              "terms)\n", double(options.ic.accuracy), st.volume_samples);
  std::printf("%-24s %12s %10s\n", "cache level", "spacing / S", "records");
  for (size_t l = 0; l < st.levels.size(); ++l)
    std::printf("  %-22zu %10.1f %% %10u\n", l, st.levels[l].spacing / 10.0, st.levels[l].records);
  std::printf("records      %u volume records%s: %.1f KiB, and %.1f KiB of lookup grid\n", st.volume_records,
              st.record_limit_reached ? " (record limit reached)" : "", double(st.volume_record_bytes) / 1024.0,
              double(st.volume_lookup_bytes) / 1024.0);
  std::printf("rays/record  %.1f\n", st.volume_records ? double(st.gather_rays) / st.volume_records : 0.0);
  std::printf("march        %.3f %% of the march steps reached no record (they took the records' mean)\n",
              100.0 * double(st.volume_missed));
}

void print_ic_stats(const Scene& scene, const RenderOptions& options, const RenderResult& r) {
  const IcSettings& s = options.ic;
  const IcStats& st = r.ic;
  if (st.volume_records > 0 || !r.volume.empty()) {
    print_volume_stats(options, r);
    return;
  }
  if (s.metric == IcMetric::Hessian)
    std::printf("cache        hessian metric (%s), eps = %g, aspect <= %g, %ux%u strata, %s%s%s, footprint %g..%g px\n",
                hessian_name(s.hessian), double(st.budget_tries ? st.budget_knob : s.error), double(s.max_aspect),
                st.strata.m, st.strata.n, s.gradients ? "gradients" : "no gradients",
                s.gradient == IcGradient::Triangles ? " (triangles)" : "", s.second_order ? " + second order" : "",
                double(s.min_px), double(s.max_px));
  else
    std::printf("cache        %s metric, a = %g, %ux%u strata, %s%s, footprint %g..%g px\n", metric_name(s.metric),
                double(st.budget_tries ? st.budget_knob : s.accuracy), st.strata.m, st.strata.n,
                s.gradients ? "gradients" : "no gradients", s.gradient == IcGradient::Triangles ? " (triangles)" : "",
                double(s.min_px), double(s.max_px));
  if (st.budget_tries)
    std::printf("budget       %u records asked, %u builds to find the threshold\n", s.target_records, st.budget_tries);
  std::printf("%-24s %10s %11s %10s\n", "cache level", "spacing", "candidates", "records");
  for (size_t l = 0; l < st.levels.size(); ++l)
    std::printf("  %-22zu %10u %11u %10u\n", l, st.levels[l].spacing, st.levels[l].candidates, st.levels[l].records);
  std::printf("records      %u (%u neighbour-clamped%s)\n", st.records, st.neighbor_clamped,
              st.record_limit_reached ? ", record limit reached" : "");
  if (st.initial_records) std::printf("loaded       %u of them (--cache-in)\n", st.initial_records);
  std::printf("rays/record  %.1f\n", rays_per_new_record(st));
  std::printf("fallback     %u of %u surface pixels\n", st.fallback_pixels, st.surface_pixels);
  if (st.rc_order > 0 || st.rc_traced_pixels > 0)
    std::printf("glossy       %u pixels from radiance records (order %u; %u of them with no record's weight, %u with "
                "records left out for lavapipe's loop budget), %u path-traced (lobes the records cannot serve, and %u "
                "seen at a grazing angle); %.2f MiB of coefficients, %.2f MiB of tables\n",
                st.rc_pixels, st.rc_order, st.rc_fallback_pixels, st.rc_cut_pixels, st.rc_traced_pixels, st.rc_grazing_pixels,
                double(st.rc_coefficient_bytes) / 1048576.0, double(st.rc_table_bytes) / 1048576.0);
  // Per glossy material: what serves it. Lobes too glossy for order 10 (GGX roughness below about
  // 0.25, docs/radiance-cache.md), and a textured lobe's texels below that, keep the path-traced rest.
  for (const RcMaterialStats& m : r.rc_materials) {
    const std::string name = material_name(scene, m.material);
    char span[96] = "";
    if (m.textured)
      std::snprintf(span, sizeof span, " (textured: roughness %.3f-%.3f, served from %.3f)", double(m.roughness_lo),
                    double(m.roughness_hi), double(std::max(m.min_roughness, m.roughness_lo)));
    if (m.order)
      std::printf("  %-20s radiance records, order %u%s: %u pixels served, %u path-traced\n", name.c_str(), m.order, span,
                  m.served_pixels, m.traced_pixels);
    else
      std::printf("  %-20s path-traced rest (%s): %u pixels\n", name.c_str(), m.why_not.c_str(), m.traced_pixels);
  }
  for (const PassTime& p : r.host_passes) std::printf("  host %-17s %10.3f ms (%u times)\n", p.name.c_str(), p.ms, p.dispatches);
}

void print_stats(const Scene& scene, const RenderOptions& options, const RenderResult& r) {
  std::string features;
  for (const std::string& f : feature_names(scene_features(scene))) features += (features.empty() ? "" : ", ") + f;
  std::printf("scene        %s (%s)\n", scene.name.c_str(), scene.source.string().c_str());
  std::printf("triangles    %zu\n", scene.triangle_count());
  std::printf("features     %s\n", features.c_str());
  std::printf("device       %s\n", r.device.c_str());
  std::printf("method       %s, max depth %u, seed %u\n", method_name(options.method), effective_max_depth(options), options.seed);
  std::printf("resolution   %ux%u\n", r.width, r.height);
  std::printf("spp          %u of %u%s\n", r.samples_done, options.spp, r.interrupted ? " (interrupted)" : "");
  if (r.textures.textures > 0) {
    std::printf("textures     %u, %.2f MiB on the device of a %llu MiB budget (--texture-memory), %u halved to fit\n",
                r.textures.textures, double(r.textures.bytes) / double(1 << 20),
                static_cast<unsigned long long>(r.textures.budget >> 20), r.textures.downscaled);
    for (const std::string& t : r.textures.sizes) std::printf("  %s\n", t.c_str());
  }
  if (!r.passes.empty()) {
    std::printf("%-24s %10s %11s %12s\n", "GPU pass", "ms", "dispatches", "ms/dispatch");
    for (const PassTime& p : r.passes) {
      const double per = p.dispatches ? p.ms / p.dispatches : 0.0;
      std::printf("  %-22s %10.3f %11u %12.4f\n", p.name.c_str(), p.ms, p.dispatches, per);
    }
  }
  if (options.method == RenderMethod::IrradianceCache) print_ic_stats(scene, options, r);
  const double gpu = gpu_ms(r);
  std::printf("GPU time     %.3f ms\n", gpu);
  if (r.compile_ms > 0.0) std::printf("compile      %.3f ms (first dispatches)\n", r.compile_ms);
  std::printf("GPU idle     %.3f ms between passes within submissions (timestamp gaps)\n", r.gpu_idle_ms);
  if (options.method == RenderMethod::IrradianceCache) {
    const double waited = std::max(0.0, r.ic_wall_ms - r.ic_gpu_ms);
    std::printf("cache wall   %.3f ms, GPU passes %.3f ms: the GPU waited %.3f ms (%.1f %%)\n", r.ic_wall_ms, r.ic_gpu_ms,
                waited, r.ic_wall_ms > 0.0 ? 100.0 * waited / r.ic_wall_ms : 0.0);
  }
  if (!r.compiled.empty()) {
    std::printf("pipelines    %zu dispatched first by this render (wall ms of that first pass, compile included; id=value)\n",
                r.compiled.size());
    for (const CompiledPipeline& c : r.compiled)
      std::printf("  %-22s %10.3f  %s\n", c.kernel.c_str(), c.first_dispatch_ms, c.constants.c_str());
  }
  std::printf("wall time    %.3f ms\n", r.wall_ms);
  std::printf("rays         %llu (%.2f Mrays/s wall", static_cast<unsigned long long>(r.rays), mrays_per_s(r.rays, r.wall_ms));
  if (gpu > 0.0) std::printf(", %.2f Mrays/s GPU", mrays_per_s(r.rays, gpu));
  std::printf(")\n");
}

void write_stats_json(const fs::path& path, const Scene& scene, const RenderOptions& options, const RenderResult& r) {
  nlohmann::json pipelines = nlohmann::json::array();
  for (const CompiledPipeline& c : r.compiled)
    pipelines.push_back({{"kernel", c.kernel}, {"constants", c.constants}, {"first_dispatch_ms", c.first_dispatch_ms}});
  nlohmann::json passes = nlohmann::json::array();
  for (const PassTime& p : r.passes) passes.push_back({{"name", p.name}, {"ms", p.ms}, {"dispatches", p.dispatches}});
  const double gpu = gpu_ms(r);
  nlohmann::json out = {
      {"scene", scene.name},
      {"scene_path", scene.source.string()},
      {"triangles", scene.triangle_count()},
      {"features", feature_names(scene_features(scene))},
      {"device", r.device},
      {"settings",
       {{"method", method_name(options.method)},
        {"spp", options.spp},
        {"width", r.width},
        {"height", r.height},
        {"seed", options.seed},
        {"max_depth", effective_max_depth(options)},
        {"rr_start_depth", options.rr_start_depth}}},
      {"passes", passes},
      {"gpu_ms", gpu},
      {"compile_ms", r.compile_ms},
      {"gpu_idle_ms", r.gpu_idle_ms},
      {"pipelines", pipelines},
      {"wall_ms", r.wall_ms},
      {"rays", r.rays},
      {"textures", {{"count", r.textures.textures}, {"bytes", r.textures.bytes}, {"budget_bytes", r.textures.budget},
                    {"downscaled", r.textures.downscaled}, {"sizes", r.textures.sizes}}},
      {"mrays_per_s", mrays_per_s(r.rays, r.wall_ms)},
      {"gpu_mrays_per_s", mrays_per_s(r.rays, gpu)},
      {"samples_done", r.samples_done},
      {"interrupted", r.interrupted}};
  nlohmann::json& o = out;
  if (options.method == RenderMethod::IrradianceCache) {
    nlohmann::json levels = nlohmann::json::array();
    for (const IcLevelStats& l : r.ic.levels)
      levels.push_back({{"spacing", l.spacing}, {"candidates", l.candidates}, {"records", l.records}});
    nlohmann::json host = nlohmann::json::array();
    for (const PassTime& p : r.host_passes) host.push_back({{"name", p.name}, {"ms", p.ms}, {"count", p.dispatches}});
    nlohmann::json& ic = o["ic"];
    const IcSettings s = ic_reported_settings(options.ic, r.ic);
    for_each_ic_output(s, k_ic_out_json, [&](const char* name, auto v) { ic[name] = json_value(v); });
#define ICVK_IC_STATS_JSON(type, member) ic[#member] = r.ic.member;
    ICVK_IC_STATS_FIELDS(ICVK_IC_STATS_JSON)
#undef ICVK_IC_STATS_JSON
    ic["strata"] = {r.ic.strata.m, r.ic.strata.n};
    ic["levels"] = levels;
    ic["rays_per_record"] = rays_per_new_record(r.ic);
    ic["host_passes"] = host;
    ic["wall_ms"] = r.ic_wall_ms;
    ic["gpu_ms"] = r.ic_gpu_ms;
    nlohmann::json rc = nlohmann::json::array();
    for (const RcMaterialStats& m : r.rc_materials)
      rc.push_back({{"material", material_name(scene, m.material)}, {"order", m.order}, {"why_not", m.why_not},
                    {"served_pixels", m.served_pixels}, {"traced_pixels", m.traced_pixels}, {"textured", m.textured},
                    {"roughness", {m.roughness_lo, m.roughness_hi}}, {"min_roughness", m.min_roughness}});
    ic["rc_materials"] = rc;
    if (r.ic.budget_tries) {
      ic["budget"] = options.ic.target_records;
      ic["budget_tries"] = r.ic.budget_tries;
    }
  }
  const std::string text = out.dump(2) + "\n";
  AtomicFile file(path);
  file.write(text.data(), text.size());
  file.commit();
}

}  // namespace

CLI::App* add_render_command(CLI::App& app, RenderCliOptions& r) {
  CLI::App* cmd = app.add_subcommand("render", "Render a scene to an EXR (with AOV layers) or a PNG");
  // Global options (--device, --validation, --quiet) may also follow `render`.
  cmd->fallthrough();
  cmd->footer("Global options --device, --validation and -q/--quiet may be given before or after `render`.");
  cmd->add_option("SCENE", r.scene, "Scene name (e.g. cornell-box) or a .json/.obj/.gltf/.glb file")->required();
  cmd->add_option("-o,--output", r.output, "Output .exr (float, AOV layers) or .png (tone-mapped sRGB); default: <scene name>.exr");
  cmd->add_option("--png-layer", r.png_layer,
                  "With a .png output: write this layer instead of the image: indirect, records (the record overlay, --method ic) or volume (light scattered in media)")
      ->check(CLI::IsMember({"image", "indirect", "records", "volume"}));
  cmd->add_option("--method", r.method, method_list(MethodSet::All, true) + "; default: pt")
      ->check(CLI::IsMember(method_names()));
  cmd->add_option("--spp", r.spp, "Samples per pixel; default: the scene's")->check(CLI::Range(1u, 1000000u));
  cmd->add_option("--texture-memory", r.texture_memory_mb,
                  "Device memory for textures, MiB (default 256): larger textures are halved until they fit")
      ->check(CLI::Range(1u, 65536u));
  cmd->add_option("--camera", r.camera, "Render from the scene file's camera N (0-based; glTF cameras); default: its first");
  cmd->add_option("--resolution", r.resolution, "Image size WxH, e.g. 640x480; default: the scene camera's")
      ->check(resolution_check());
  cmd->add_option("--seed", r.seed, "Random seed (any 32-bit unsigned value); default: the scene's");
  cmd->add_option("--max-depth", r.max_depth, "Bounces, 1 = direct lighting only; default: the scene's")
      ->check(CLI::Range(1u, 64u));
  cmd->add_option("--rr-start-depth", r.rr_start_depth,
                  "Russian roulette from this bounce on (above --max-depth: never); default: the scene's")
      ->check(CLI::Range(1u, 64u));
  cmd->add_option("--backend", r.backend, "gpu (Vulkan) or cpu (the reference renderer, slow)")
      ->check(CLI::IsMember({"gpu", "cpu"}))
      ->capture_default_str();
  cmd->add_option("--exposure", r.exposure, "Exposure in stops applied before tone mapping (PNG only)")
      ->check(k_exposure_check)
      ->capture_default_str();
  const char* ic = "Irradiance cache (--method ic)";
  add_ic_settings_options(cmd, r.ic, ic);
  cmd->add_option("--cache-in", r.cache_in,
                  "Start from the records of this cache file (docs/cache-file.md); new ones only where they leave pixels uncovered")
      ->group(ic);
  cmd->add_option("--cache-out", r.cache_out, "Write the records the render ends with to this cache file")->group(ic);
  cmd->add_flag("--ic-reuse-only", r.ic_reuse_only, "With --cache-in: use the loaded records only, add none")->group(ic);
  cmd->add_flag("--pixel-centres", r.pixel_centres,
                "Path tracer: camera rays through pixel centres, not jittered (no anti-aliasing; what direct and ic see)");
  cmd->add_flag("--stats", r.stats, "Print scene, device, GPU time per pass and Mrays/s after the render");
  cmd->add_option("--stats-json", r.stats_json, "Also write the statistics as JSON to this file");
  return cmd;
}

int run_render(const GlobalOptions& global, const RenderCliOptions& cli) {
  install_interrupt_handler();
  const fs::path scene_path = resolve_scene_path(cli.scene);
  // Scene::name is the file's stem, known before loading: outputs are checked first, so a bad
  // output path fails before a long load and render rather than after.
  const fs::path output = cli.output.empty() ? fs::path(scene_path.stem().string() + ".exr") : fs::path(cli.output);
  const OutputFormat format = output_format(output);
  if (cli.png_layer != "image" && format != OutputFormat::Png)
    throw std::invalid_argument("--png-layer " + cli.png_layer + " needs a .png output (an .exr holds every layer)");
  if (cli.png_layer == "records" && !cli.method.empty() && !method_info(parse_method(cli.method)).render_cache)
    throw std::invalid_argument("--png-layer records needs --method ic (the record overlay)");
  check_writable(output);
  if (!cli.stats_json.empty()) check_writable(cli.stats_json);
  check_cache_options(cli);
  if (!cli.cache_out.empty()) check_writable(cli.cache_out);

  fault_phase("load");
  Scene scene = load_scene(scene_path);
  if (interrupt_requested()) {
    if (!global.quiet) std::cerr << "interrupted while loading the scene; nothing written\n";
    return 130;
  }
  if (scene.dropped_degenerate && !global.quiet) {
    std::cerr << scene.source.string() << ": dropped " << scene.dropped_degenerate << " degenerate triangle"
              << (scene.dropped_degenerate == 1 ? "" : "s") << "\n";
  }
  if (!global.quiet) {
    for (const std::string& w : scene.warnings) std::cerr << "icvk: warning: " << w << "\n";
  }
  if (cli.camera) select_camera(scene, *cli.camera);
  if (cli.texture_memory_mb) scene.settings.texture_budget_mb = *cli.texture_memory_mb;
  RenderOptions options = render_options(scene, cli);
  // An automatic camera frames the scene for the image shape actually rendered.
  if (scene.camera_framed) scene.camera = framed_camera(scene, options.width, options.height);
  const bool cache_files = !cli.cache_in.empty() || !cli.cache_out.empty();
  const SceneIdentity identity = cache_files ? scene_identity(scene) : SceneIdentity{};
  if (!cli.cache_in.empty()) {
    options.ic_initial_records = load_cache(cli.cache_in, scene, identity, options, global.quiet);
    options.ic_records_only = cli.ic_reuse_only;
  }
  const RenderResult result = render(global, cli, scene, options);

  const bool wrote = result.samples_done > 0 || (options.method == RenderMethod::IrradianceCache && !result.color.empty());  // an image of no samples holds nothing worth keeping
  fault_phase("write");
  if (wrote) write_image(output, format, scene, options, result, cli.exposure, cli.png_layer);
  // A build stopped early still made valid records: they are kept (a later --cache-in completes them).
  const bool save_cache_file = !cli.cache_out.empty() && (!result.interrupted || !result.ic_records.empty());
  if (save_cache_file) save_cache(cli.cache_out, scene, identity, options, result);
  if (cli.stats) print_stats(scene, options, result);
  if (!cli.stats_json.empty()) write_stats_json(cli.stats_json, scene, options, result);
  if (!result.interrupted && interrupt_requested()) {
    // The Ctrl-C came after the render: every output above was written whole (atomically).
    if (!global.quiet) std::cerr << "interrupted after the render; the outputs were written complete\n";
    return 130;
  }
  if (!result.interrupted) return 0;
  if (save_cache_file && !global.quiet)
    std::cerr << "wrote the " << result.ic_records.size() << " records made so far to " << cli.cache_out << "\n";
  if (!global.quiet) {
    if (wrote && options.method == RenderMethod::IrradianceCache && result.samples_done == options.spp)
      std::cerr << "interrupted during the cache build after " << result.ic.records << " records in "
                << result.ic.levels.size() << " levels (pixels they do not reach use the fallback); wrote "
                << output.string() << "\n";
    else if (wrote)
      std::cerr << "interrupted after " << result.samples_done << " of " << options.spp << " samples; wrote "
                << output.string() << "\n";
    else
      std::cerr << "interrupted before the first sample; nothing written\n";
  }
  return 130;
}

}  // namespace icvk::cli
