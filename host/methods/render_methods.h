// render_methods.h: the render methods in one table, read by render_gpu (methods/renderer.h), the
// preview's renderer (host/view/) and the command line (--method). A method is either a per-pixel
// sample method (a kernel each dispatch of which adds one sample to every pixel: pt, direct) or a
// cache method (a function that runs the rest of the render after the primary pass: ic). Adding a
// method is adding a row here.
#pragma once
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "render/cache_steps.h"
#include "render/render_passes.h"

namespace icvk {

// A cache method's render after the primary pass (the G-buffer is on the GPU): fills acc and r.
using CacheRender = void (*)(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                             const gpu::FrameUniforms& frame, RenderBuffers& buffers, const RenderOptions& options,
                             uint64_t invocations, vk::TimingTable& timings, RenderAccumulators& acc, RenderResult& r,
                             const RenderProgress& progress, const CacheProgress& cache_progress);

struct MethodInfo {
  RenderMethod method;
  const char* name;         // "pt": --method, the EXR attribute icvk.method, --stats-json settings.method
  const char* description;  // "path tracer": the --method help
  // Per-pixel sample methods: the kernel (shaders/passes/) and the pass its dispatches are timed as.
  const char* kernel;  // "passes/pathtrace"; null for a cache method
  const char* pass;    // "pathtrace"
  // The kernel for scenes with participating media ("passes/pathtrace_media", timed as the same
  // pass); null: the method does not render media yet, and a scene with media is an error.
  const char* media_kernel;
  CacheRender render_cache;  // cache methods: everything after the primary pass; null otherwise
  MakeCacheSteps cache_steps;  // cache methods: the same as steps, for the preview; null otherwise
  bool cpu_backend;          // `icvk render --backend cpu` renders it (src/render/cpu_renderer.h)
  bool preview;              // `icvk view` offers it
};

// Throws std::invalid_argument, naming `scene_name` and the method, when the scene has
// participating media (k_feature_media in feature_mask) and method m does not render them yet.
void check_renders_media(const MethodInfo& m, uint32_t feature_mask, const std::string& scene_name);
// The kernel a sample method dispatches for a scene with these features (its media kernel in a
// scene with media), and the descriptor types it binds. Calls check_renders_media.
struct SampleKernel {
  const char* kernel;
  const std::vector<VkDescriptorType>* bindings;
};
SampleKernel sample_kernel(const MethodInfo& m, uint32_t feature_mask, const std::string& scene_name);

// Every method, in the order --help lists them.
std::span<const MethodInfo> render_methods();
// The row of `m` (every RenderMethod has one).
const MethodInfo& method_info(RenderMethod m);
// The row named `name`, or null.
const MethodInfo* find_method(std::string_view name);

// Which methods a command offers: all (`icvk render`), the preview's, the CPU backend's.
enum class MethodSet { All, Preview, CpuBackend };
// The method of `set` named `name`; throws std::invalid_argument naming those there are.
RenderMethod parse_method(std::string_view name, MethodSet set = MethodSet::All);
// The names (for CLI::IsMember); "pt, direct or ic", or with descriptions
// "pt (path tracer), direct (direct lighting only) or ic (irradiance cache)" (the --method help).
std::vector<std::string> method_names(MethodSet set = MethodSet::All);
std::string method_list(MethodSet set = MethodSet::All, bool descriptions = false);

}  // namespace icvk
