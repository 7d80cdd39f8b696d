#pragma once
// Entry points of the icvk subcommands; each returns the process exit code.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ic/ic_settings_fields.h"
#include "vk/context.h"

namespace CLI {
class App;
}

namespace icvk::cli {

struct GlobalOptions {
  std::string device;  // --device NAME|INDEX
  bool validation = false;
  bool quiet = false;  // --quiet: no progress or diagnostics on stderr
};

struct BenchOptions {
  std::vector<std::string> scenes;  // names or paths; empty: cornell-box and bench-large
  uint32_t rays = 1u << 20;
  uint32_t repeat = 3;
  bool no_cpu = false;
  std::string json;
};

struct BenchMaterialsOptions {
  std::string scene = "cornell-glossy";
  uint32_t size = 256;
  uint32_t spp = 16;
  uint32_t repeat = 3;
  std::string json;
};

struct BenchIcOptions {
  std::string scene = "cornell-box";
  std::vector<float> accuracies;  // empty: the bench's defaults
  uint32_t size = 512;
  IcSettingsInput ic;  // the options of ICVK_IC_SETTINGS_FIELDS (src/ic/ic_settings_fields.h)
  uint32_t worst = 0;
  std::string json;
};

// `icvk render`: what was given on the command line; unset values keep the scene's own settings.
struct RenderCliOptions {
  std::string scene;   // name ("cornell-box") or .json/.obj path
  std::string output;  // .exr or .png; empty: "<scene name>.exr" in the current directory
  std::string method;  // "pt" or "direct"; empty: the scene's default
  std::optional<uint32_t> spp, seed, max_depth, rr_start_depth;
  std::optional<uint32_t> camera;  // an index into the scene's cameras (glTF); empty: its first
  std::optional<uint32_t> texture_memory_mb;  // RenderSettings::texture_budget_mb
  std::string resolution;  // "WxH"; empty: the scene camera's
  std::string backend = "gpu";
  float exposure = 0.0f;  // EV, for PNG output
  bool stats = false, pixel_centres = false;
  std::string stats_json;
  std::string png_layer = "image";  // with a .png output: image, indirect or records
  IcSettingsInput ic;  // --method ic: the options of ICVK_IC_SETTINGS_FIELDS (src/ic/ic_settings_fields.h)
  // Cache files (docs/cache-file.md): records to start from, where to write the records, and
  // whether to use the loaded ones only (no new records).
  std::string cache_in, cache_out;
  bool ic_reuse_only = false;
};

struct ReferenceCliOptions {
  std::string scene, output, resolution;
  std::optional<uint32_t> spp, max_spp, max_depth, seed;
  std::optional<double> rel_error;
  bool pixel_centres = false;
};

struct DiffCliOptions {
  std::string image, reference, layer, crop, heatmap, json;
  double epsilon = 1e-2, z = 3.0, heatmap_scale = 0.5;
};

struct StudyCliOptions {
  std::vector<std::string> scenes;
  std::string out;
  bool quick = false, hard_cases = false, no_plots = false;
  std::string resolution;
  std::optional<double> reference_error;
  std::optional<uint32_t> reference_max_spp;
  std::vector<std::string> methods;  // subset of the method table (ids); empty: all
  std::vector<uint32_t> spp, budgets;
  std::vector<float> accuracies;
  std::vector<float> errors;  // Hessian methods' eps ladder
  std::optional<uint32_t> cache_spp;  // the caches' direct pass
};

// `icvk view`: the interactive preview (host/view/); unset values keep the scene's own settings.
struct ViewCliOptions {
  std::string scene, method, resolution, camera_path, screenshot, stats_json, reference, panel, level_screenshots,
      inspect;
  std::optional<uint32_t> spp, seed, max_depth, frames, camera, advance_at_level;
  std::optional<float> frame_budget;
  float exposure = 0.0f;
  bool no_panel = false;
  IcSettingsInput ic;  // --method ic: the options of ICVK_IC_SETTINGS_FIELDS, as `icvk render` has them
};

vk::ContextOptions context_options(const GlobalOptions& options);

int run_devices(const GlobalOptions& options);
int run_bench_traversal(const GlobalOptions& options, const BenchOptions& bench);
int run_bench_ic(const GlobalOptions& options, const BenchIcOptions& bench);
int run_bench_materials(const GlobalOptions& options, const BenchMaterialsOptions& bench);
// Adds the `render` subcommand and its options (validated while parsing) to `app`.
CLI::App* add_render_command(CLI::App& app, RenderCliOptions& render);
int run_render(const GlobalOptions& options, const RenderCliOptions& render);
CLI::App* add_reference_command(CLI::App& app, ReferenceCliOptions& reference);
int run_reference(const GlobalOptions& options, const ReferenceCliOptions& reference);
CLI::App* add_diff_command(CLI::App& app, DiffCliOptions& diff);
int run_diff(const GlobalOptions& options, const DiffCliOptions& diff);
CLI::App* add_study_command(CLI::App& app, StudyCliOptions& study);
int run_study(const GlobalOptions& options, const StudyCliOptions& study);
CLI::App* add_view_command(CLI::App& app, ViewCliOptions& view);
int run_view(const GlobalOptions& options, const ViewCliOptions& view);

// `icvk cache info FILE` and `icvk cache dump FILE --csv [-o out.csv]`.
struct CacheCliOptions {
  std::string action;  // "info" or "dump", set while parsing
  std::string file, output;
  bool csv = false;
};
CLI::App* add_cache_command(CLI::App& app, CacheCliOptions& cache);
int run_cache(const GlobalOptions& options, const CacheCliOptions& cache);

}  // namespace icvk::cli
