#include "view/progressive_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "methods/render_methods.h"
#include "render/frame_setup.h"
#include "render/render_passes.h"
#include "render/scene_tables.h"
#include "render/cache_steps.h"
#include "shared/pixel_tiles.h"
#include "view/sample_slicer.h"
#include "vk/pipeline.h"

namespace icvk::view {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Records made with these options may serve a render with those: everything a record depends
// on but the camera. The cache settings are those ICVK_IC_SETTINGS_FIELDS marks as shaping the
// records: gradients and second-order extrapolation change only the interpolation
// (ic_interpolate.h), not which records are made or what they hold, so toggling them keeps the cache.
bool same_records(const RenderOptions& a, const RenderOptions& b) {
  return a.method == b.method && a.seed == b.seed && a.max_depth == b.max_depth && a.rr_start_depth == b.rr_start_depth &&
         same_record_settings(a.ic, b.ic);
}

}  // namespace

struct ProgressiveRenderer::State {
  vk::Context ctx;
  vk::PipelineLibrary pipelines;
  Scene scene;
  SceneTables tables;
  RenderBuffers buffers;
  SliceBudget budget;  // learns the costs from job to job while the frame budget stays the same
  State(const vk::ContextOptions& o, const Scene& s, const RenderOptions& first)
      : ctx(o), pipelines(ctx), scene(s), tables(build_scene_tables(scene)),
        buffers(ctx, tables, frame_uniforms(scene, tables, first), size_t{first.width} * first.height) {}
};

ProgressiveRenderer::ProgressiveRenderer(const vk::ContextOptions& options, const Scene& scene, uint32_t width,
                                         uint32_t height, KeptRecords initial)
    : width_(width), height_(height), kept_(std::move(initial)) {
  RenderOptions first = default_render_options(scene);
  first.width = width;
  first.height = height;
  state_ = std::make_unique<State>(options, scene, first);
  check_image_fits(state_->ctx, width, height);
  device_name_ = state_->ctx.info().name;
  cpu_device_ = state_->ctx.info().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  thread_ = std::thread([this] { run(); });
}

ProgressiveRenderer::~ProgressiveRenderer() { stop(); }

void ProgressiveRenderer::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

uint64_t ProgressiveRenderer::submit(const ViewJob& job) {
  if (job.options.width != width_ || job.options.height != height_)
    throw std::invalid_argument("the preview renders " + std::to_string(width_) + "x" + std::to_string(height_) + " only");
  std::lock_guard<std::mutex> lock(mutex_);
  pending_ = job;
  ++generation_;
  wake_.notify_all();
  return generation_;
}

std::shared_ptr<const ViewSnapshot> ProgressiveRenderer::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return snapshot_;
}

KeptRecords ProgressiveRenderer::kept_records() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return kept_;
}

std::string ProgressiveRenderer::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return progress_.stage;
}

void ProgressiveRenderer::check() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

bool ProgressiveRenderer::superseded(uint64_t generation) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stop_ || generation_ != generation;
}

void ProgressiveRenderer::publish(std::shared_ptr<const ViewSnapshot> s) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (s->job == generation_) snapshot_ = std::move(s);
}

void ProgressiveRenderer::set_status(std::string s) {
  std::lock_guard<std::mutex> lock(mutex_);
  progress_.stage = std::move(s);
  if (state_) progress_.slice_ms = state_->budget.last_ms();
}

void ProgressiveRenderer::update_progress(const std::function<void(ViewProgress&)>& change) {
  std::lock_guard<std::mutex> lock(mutex_);
  change(progress_);
}

ViewProgress ProgressiveRenderer::progress() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return progress_;
}

void ProgressiveRenderer::run() {
  for (;;) {
    ViewJob job;
    uint64_t generation = 0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
      if (stop_) return;
      job = *pending_;
      pending_.reset();
      generation = generation_;
    }
    try {
      run_job(job, generation);
      if (!superseded(generation)) set_status("done");
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      progress_.stage = "error";
      return;
    }
  }
}

// One job's state, shared by its steps.
struct ProgressiveRenderer::JobContext {
  const ViewJob& job;
  uint64_t generation;
  Clock::time_point start;
  gpu::FrameUniforms frame;
  vk::TimingTable timings;
  RenderAccumulators acc;  // the G-buffer (colour and direct filled per snapshot)
  RenderResult base;       // device, compile time, the primary pass
};

void ProgressiveRenderer::run_job(const ViewJob& job, uint64_t generation) {
  State& st = *state_;
  const RenderOptions& o = job.options;
  Scene scene = st.scene;
  scene.camera = job.camera;
  JobContext j{job, generation, Clock::now(), frame_uniforms(scene, st.tables, o), {}, {}, {}};
  st.buffers.frame.upload(st.ctx, &j.frame, sizeof j.frame);
  if (st.budget.budget_ms() != job.frame_budget_ms) st.budget = SliceBudget(job.frame_budget_ms);
  update_progress([&](ViewProgress& p) { p = ViewProgress{}; p.budget_ms = job.frame_budget_ms; p.spp = o.spp; });

  j.base.device = device_name_;
  check_renders_media(method_info(o.method), st.tables.feature_mask, st.scene.source.filename().string());
  set_status("primary pass");
  j.base.compile_ms += run_primary_pass(st.ctx, st.pipelines, st.tables, st.buffers.bindings(),
                                        gpu::tiled_invocations(o.width, o.height), j.timings);
  add_pass_time(j.base.passes, j.timings, "primary", 1);
  download_gbuffer(st.ctx, st.buffers, size_t{o.width} * o.height, j.acc);
  if (method_info(o.method).cache_steps) run_cache_job(j);
  else run_sample_job(j);
}

// A cache method: the first direct sample and the kept records at once, then each level of the
// build as it lands, then the rest of the direct pass.
void ProgressiveRenderer::run_cache_job(JobContext& j) {
  State& st = *state_;
  const RenderOptions& o = j.job.options;
  const MethodInfo& method = method_info(o.method);
  const uint64_t generation = j.generation;
  RenderOptions with_records = o;
  const KeptRecords kept = kept_records();
  // Radiance records travel with their coefficients; the same record settings give the same order.
  if (kept.records && same_records(kept.options, o)) with_records.ic_initial_records = kept.records;
  const std::unique_ptr<CacheSteps> steps =
      method.cache_steps(st.ctx, st.pipelines, st.tables, j.frame, st.buffers, with_records, j.timings);
  steps->set_slice_budget(&st.budget);
  std::optional<SampleSlicer> direct;
  if (const vk::ComputePipeline* kernel = steps->direct_pipeline())
    direct.emplace(st.ctx, st.buffers, *kernel, "direct", steps->direct_flags(), o, j.timings, st.budget);
  const auto keep_going = [&] { return !superseded(generation); };
  const auto samples = [&] { return direct ? direct->samples() : 0u; };

  RenderResult build = j.base;  // the build's stats and host passes
  const auto positions = std::make_shared<const std::vector<glm::vec4>>(j.acc.position_depth);
  const auto normals = std::make_shared<const std::vector<glm::vec4>>(j.acc.normal_material);
  uint32_t levels_done = 0, levels = 0;
  Clock::time_point last_shown = Clock::now();
  // The image from the last splat and the direct pass so far.
  const auto show = [&](std::string stage, bool complete) {
    auto snap = std::make_shared<ViewSnapshot>();
    snap->job = generation;
    snap->options = o;
    snap->stage = std::move(stage);
    snap->levels_done = levels_done;
    snap->levels = levels;
    snap->complete = complete;
    snap->position_depth = positions;
    snap->normal_material = normals;
    snap->push = steps->push();
    snap->frame = j.frame;
    RenderAccumulators shown = j.acc;
    if (direct) direct->shown(shown);
    else shown.color.assign(j.acc.position_depth.size(), glm::dvec4(0.0)), shown.direct = shown.color;
    RenderResult& r = snap->result;
    r = build;
    finish_images(shown, o.width, o.height, samples(), r);
    steps->resolve(shown, r);
    r.samples_done = samples();
    if (direct) add_pass_time(r.passes, j.timings, "direct", samples());
    r.wall_ms = snap->job_ms = ms_since(j.start);
    r.ic_wall_ms = r.wall_ms;
    last_shown = Clock::now();
    publish(std::move(snap));
  };
  const auto keep = [&] {
    // Records made before an interruption are as valid as the others: the next view keeps them.
    CacheRecords records = steps->records();
    if (records.empty()) return;
    std::lock_guard<std::mutex> lock(mutex_);
    kept_.records = std::make_shared<const CacheRecords>(std::move(records));
    kept_.options = o;
  };
  const auto direct_status = [&] {
    set_status(std::string(method.name) + ": direct pass " + std::to_string(samples()) + " of " + std::to_string(o.spp) +
               " spp");
    update_progress([&](ViewProgress& p) { p.samples = samples(); });
  };

  // 1. The first image: one direct sample, and the kept records (none: the fallback).
  direct_status();
  if (direct && !direct->add_sample(keep_going)) return;
  direct_status();
  if (!steps->splat(keep_going)) return;
  show(with_records.ic_initial_records ? "kept records, before the build" : "direct light only, before the build", false);

  // 2. The build, one image per level.
  steps->set_level_hook([&](uint32_t done, uint32_t all) {
    levels_done = done, levels = all;
    update_progress([&](ViewProgress& p) { p.levels_done = done, p.levels = all; });
    if (!steps->splat(keep_going)) return false;
    show("level " + std::to_string(done) + " of " + std::to_string(all), false);
    return keep_going();
  });
  const CacheProgress cache_progress = [&](uint32_t level, uint32_t all, uint32_t records, uint64_t) {
    set_status(std::string(method.name) + ": level " + std::to_string(level + 1 > all ? all : level + 1) + " of " +
               std::to_string(all) + ", " + std::to_string(records) + " records");
    update_progress([&](ViewProgress& p) { p.levels = all, p.records = records; });
    return keep_going();
  };
  const bool built = steps->build(build, cache_progress);
  keep();
  if (!built || superseded(generation)) return;
  levels_done = levels = static_cast<uint32_t>(build.ic.levels.size());
  if (!steps->splat(keep_going)) return;

  // 3. The rest of the direct pass over the finished cache: an image every quarter second.
  constexpr double k_show_every_ms = 250.0;
  while (direct && !direct->done()) {
    if (!direct->add_sample(keep_going)) return;
    direct_status();
    if (!direct->done() && ms_since(last_shown) >= k_show_every_ms) show("direct pass over the final cache", false);
  }
  show("final", true);
}

// A per-pixel sample method (the path tracer, direct lighting): one sample at a time.
void ProgressiveRenderer::run_sample_job(JobContext& j) {
  State& st = *state_;
  const RenderOptions& o = j.job.options;
  const MethodInfo& method = method_info(o.method);
  const char* pass = method.pass;
  const SampleKernel kernel = sample_kernel(method, st.tables.feature_mask, st.scene.source.filename().string());
  const vk::ComputePipeline& sampler = render_pipeline(st.pipelines, kernel.kernel, st.tables.feature_mask, *kernel.bindings);
  SampleSlicer slicer(st.ctx, st.buffers, sampler, pass, 0u, o, j.timings, st.budget);
  const auto keep_going = [&] { return !superseded(j.generation); };
  while (!slicer.done()) {
    if (superseded(j.generation)) return;
    set_status(std::string(pass) + ": " + std::to_string(slicer.samples()) + " of " + std::to_string(o.spp) + " spp");
    if (!slicer.add_sample(keep_going)) return;
    update_progress([&](ViewProgress& p) { p.samples = slicer.samples(); });
    RenderAccumulators shown = j.acc;
    slicer.shown(shown);
    auto snap = std::make_shared<ViewSnapshot>();
    snap->job = j.generation;
    snap->options = o;
    finish_images(shown, o.width, o.height, slicer.samples(), snap->result);
    snap->result.device = device_name_;
    snap->result.compile_ms = j.base.compile_ms;
    snap->result.passes = j.base.passes;
    add_pass_time(snap->result.passes, j.timings, pass, slicer.samples());
    snap->result.wall_ms = ms_since(j.start);
    snap->complete = slicer.done();
    snap->stage = snap->complete ? "final" : std::to_string(slicer.samples()) + " of " + std::to_string(o.spp) + " spp";
    snap->job_ms = ms_since(j.start);
    publish(std::move(snap));
  }
}

}  // namespace icvk::view
