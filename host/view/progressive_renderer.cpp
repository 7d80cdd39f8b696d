#include "view/progressive_renderer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "methods/render_methods.h"
#include "render/frame_setup.h"
#include "render/render_passes.h"
#include "render/scene_tables.h"
#include "shared/pixel_tiles.h"
#include "vk/pipeline.h"

namespace icvk::view {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The headless render's samples per submission (host/render/render_passes.cpp): the GPU sums that
// many samples in float before the host adds them in double. The preview submits one sample at a
// time but adds them in float in the same groups, so its finished image has the same bits.
uint32_t headless_group(const RenderOptions& o, size_t pixels) {
  constexpr uint64_t k_pixel_samples = uint64_t{1} << 20;
  constexpr uint32_t k_max = 64;
  if (o.samples_per_submission > 0) return std::min(o.samples_per_submission, k_max);
  return static_cast<uint32_t>(std::clamp<uint64_t>(k_pixel_samples / pixels, 1, k_max));
}

// Records made with these options may serve a render with those: everything a record depends
// on but the camera. The cache settings are those ICVK_IC_SETTINGS_FIELDS marks as shaping the
// records: gradients and second-order extrapolation change only the interpolation
// (ic_interpolate.h), not which records are made or what they hold, so toggling them keeps the cache.
bool same_records(const RenderOptions& a, const RenderOptions& b) {
  return a.method == b.method && a.seed == b.seed && a.max_depth == b.max_depth && a.rr_start_depth == b.rr_start_depth &&
         same_record_settings(a.ic, b.ic);
}

void add_float(std::vector<glm::vec4>& sums, const std::vector<glm::vec4>& batch) {
  for (size_t i = 0; i < sums.size(); ++i) sums[i] += batch[i];
}

}  // namespace

struct ProgressiveRenderer::State {
  vk::Context ctx;
  vk::PipelineLibrary pipelines;
  Scene scene;
  SceneTables tables;
  RenderBuffers buffers;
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
  thread_ = std::thread([this] { run(); });
}

ProgressiveRenderer::~ProgressiveRenderer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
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
  return status_;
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
  status_ = std::move(s);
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
      status_ = "error";
      return;
    }
  }
}

void ProgressiveRenderer::run_job(const ViewJob& job, uint64_t generation) {
  State& st = *state_;
  const Clock::time_point start = Clock::now();
  const RenderOptions& o = job.options;
  const uint32_t w = o.width, h = o.height;
  const size_t pixels = size_t{w} * h;
  const uint64_t invocations = gpu::tiled_invocations(w, h);
  Scene scene = st.scene;
  scene.camera = job.camera;
  const gpu::FrameUniforms frame = frame_uniforms(scene, st.tables, o);
  st.buffers.frame.upload(st.ctx, &frame, sizeof frame);
  const std::vector<vk::Binding> bindings = st.buffers.bindings();

  vk::TimingTable timings;
  RenderResult r;
  r.device = device_name_;
  set_status("primary pass");
  r.compile_ms += run_primary_pass(st.ctx, st.pipelines, st.tables, bindings, invocations, timings);
  add_pass_time(r.passes, timings, "primary", 1);
  RenderAccumulators acc;

  const MethodInfo& method = method_info(o.method);
  if (method.render_cache) {
    RenderOptions with_records = o;
    const KeptRecords kept = kept_records();
    if (kept.records && same_records(kept.options, o)) with_records.ic_initial_records = kept.records;
    const RenderProgress progress = [&](uint32_t samples, uint64_t) {
      set_status(std::string(method.name) + ": direct pass " + std::to_string(samples) + " of " + std::to_string(o.spp) +
                 " spp");
      return !superseded(generation);
    };
    const CacheProgress cache_progress = [&](uint32_t level, uint32_t levels, uint32_t records, uint64_t) {
      set_status(std::string(method.name) + ": level " + std::to_string(level) + " of " + std::to_string(levels) + ", " +
                 std::to_string(records) + " records");
      return !superseded(generation);
    };
    method.render_cache(st.ctx, st.pipelines, st.tables, frame, st.buffers, with_records, invocations, timings, acc, r,
                        progress, cache_progress);
    // Records made before an interruption are as valid as the others: the next view keeps them.
    if (!r.ic_records.empty()) {
      std::lock_guard<std::mutex> lock(mutex_);
      kept_.records = std::make_shared<const std::vector<gpu::IcRecord>>(r.ic_records);
      kept_.options = o;
    }
    if (r.interrupted || superseded(generation)) return;
    auto s = std::make_shared<ViewSnapshot>();
    s->job = generation;
    s->options = o;
    s->result = std::move(r);
    s->result.wall_ms = ms_since(start);
    s->complete = true;
    s->job_ms = ms_since(start);
    publish(std::move(s));
    return;
  }

  // A per-pixel sample method (the path tracer, direct lighting): one sample per submission.
  const char* pass = method.pass;
  const vk::ComputePipeline& sampler = render_pipeline(st.pipelines, method.kernel, st.tables.feature_mask);
  download_gbuffer(st.ctx, st.buffers, pixels, acc);
  acc.color.assign(pixels, glm::dvec4(0.0));
  acc.direct.assign(pixels, glm::dvec4(0.0));
  RenderAccumulators shown = acc;  // acc plus the group in progress, for the partial images
  std::vector<glm::vec4> group_color(pixels, glm::vec4(0.0f)), group_direct(pixels, glm::vec4(0.0f));
  const uint32_t group = headless_group(o, pixels);
  uint32_t in_group = 0;
  for (uint32_t s = 0; s < o.spp; ++s) {
    if (superseded(generation)) return;
    set_status(std::string(pass) + ": " + std::to_string(s) + " of " + std::to_string(o.spp) + " spp");
    {
      vk::CommandBatch batch(st.ctx, "view samples", &timings);
      batch.fill_buffer(st.buffers.accum_color, 0u);
      batch.fill_buffer(st.buffers.accum_direct, 0u);
      batch.barrier();
      batch.begin_pass(pass);
      const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(sampler, invocations);
      const gpu::SamplePush push{s, 1u, 0u, 0u};
      batch.dispatch(sampler, std::span<const vk::Binding>(bindings), push, grid.x, grid.y);
      batch.end_pass();
      batch.submit_and_wait();
    }
    add_float(group_color, st.buffers.accum_color.download<glm::vec4>(st.ctx, pixels));
    add_float(group_direct, st.buffers.accum_direct.download<glm::vec4>(st.ctx, pixels));
    const bool last = s + 1 == o.spp;
    if (++in_group == group || last) {
      add_sums(acc.color, group_color);
      add_sums(acc.direct, group_direct);
      std::fill(group_color.begin(), group_color.end(), glm::vec4(0.0f));
      std::fill(group_direct.begin(), group_direct.end(), glm::vec4(0.0f));
      in_group = 0;
    }
    shown.color = acc.color;
    shown.direct = acc.direct;
    add_sums(shown.color, group_color);
    add_sums(shown.direct, group_direct);
    auto snap = std::make_shared<ViewSnapshot>();
    snap->job = generation;
    snap->options = o;
    finish_images(shown, w, h, s + 1, snap->result);
    snap->result.device = device_name_;
    snap->result.compile_ms = r.compile_ms;
    snap->result.passes = r.passes;
    add_pass_time(snap->result.passes, timings, pass, s + 1);
    snap->result.wall_ms = ms_since(start);
    snap->complete = last;
    snap->job_ms = ms_since(start);
    publish(std::move(snap));
  }
}

}  // namespace icvk::view
