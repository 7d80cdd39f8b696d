#include "ic/ic_render.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <limits>
#include <memory>

#include "ic/cache_builder.h"
#include "ic/radiance_tables.h"
#include "ic/record_overlay.h"
#include "ic/volume_cache.h"
#include "shared/rc_layout.h"
#include "shared/bvh_layout.h"
#include "shared/features.h"
#include "shared/ic_common.h"
#include "shared/layout.h"
#include "util/fault.h"

namespace icvk {
namespace {

// The fallback for pixels no record reaches and whose tile holds none: the records' mean
// irradiance (0 with no records at all). It is counted (IcStats::fallback_pixels), never hidden.
glm::vec3 mean_irradiance(const std::vector<gpu::IcRecord>& records) {
  glm::dvec3 sum(0.0);
  for (const gpu::IcRecord& r : records) sum += glm::dvec3(r.irradiance);
  return records.empty() ? glm::vec3(0.0f) : glm::vec3(sum / double(records.size()));
}

// The irradiance cache's steps after the primary pass (render/cache_steps.h).
class IcSteps final : public CacheSteps {
 public:
  IcSteps(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables, const gpu::FrameUniforms& frame,
          RenderBuffers& buffers, const RenderOptions& options, vk::TimingTable& timings)
      : ctx_(ctx),
        options_(options),
        frame_(frame),
        timings_(timings),
        glossy_((tables.feature_mask & gpu::k_feature_glossy) != 0u),
        plan_(plan_radiance_records(tables, checked(options.ic, glossy_))),
        kind_(record_kind_for(tables.features, plan_.order)),
        radiance_(plan_.order > 0 ? std::make_unique<RadianceTables>(ctx, tables, plan_) : nullptr),
        builder_(ctx, pipelines, tables, frame, buffers, options.ic,
                 ic_push(options.ic, 2.0f * tables.scene_radius, effective_max_depth(options)), timings,
                 kind_ ? *kind_ : irradiance_records(), radiance_.get()) {
    // The direct pass (emission seen, one-bounce light) per pixel, unless the records hold it. On
    // glossy surfaces the radiance records do not serve, it also path-traces the indirect light of
    // the BSDF's non-Lambertian rest (shared/path_tracer.h direct_sample): slower, never wrong.
    if (!options.ic.cache_direct) direct_ = &render_pipeline(pipelines, "passes/direct", tables.feature_mask);
    if (options.ic_initial_records) builder_.set_records(*options.ic_initial_records);
  }

  const vk::ComputePipeline* direct_pipeline() const override { return direct_; }
  // The glossy rest is path-traced for the lobes without radiance records and, with
  // --rc-min-view-cos, for the pixels seen too grazing for them (shared/rc_layout.h
  // rc_serves_view); where the records serve a pixel, the resolve takes the direct light alone.
  uint32_t direct_flags() const override {
    const bool rest = !radiance_ || plan_.any_unserved_glossy || options_.ic.rc_min_view_cos > 0.0f;
    return glossy_ && rest ? gpu::k_sample_glossy_indirect : 0u;
  }
  void set_slice_budget(SliceBudget* budget) override { builder_.set_slice_budget(budget); }
  void set_level_hook(std::function<bool(uint32_t, uint32_t)> hook) override { builder_.set_level_hook(std::move(hook)); }

  bool build(RenderResult& r, const CacheProgress& progress) override {
    r.ic.initial_records = options_.ic_initial_records ? static_cast<uint32_t>(options_.ic_initial_records->size()) : 0u;
    if (options_.ic_records_only || !kind_) {
      r.ic.records = static_cast<uint32_t>(builder_.records().size());
      r.ic.strata = ic_strata(options_.ic.rays);  // the settings' (the build, skipped here, would set it)
      return true;
    }
    return builder_.build(r.ic, r.host_passes, progress);
  }

  CacheRecords records() const override { return builder_.cache_records(); }
  // Radiance records' coefficients (none for irradiance records), for a cache file.
  std::vector<float> coefficients() const {
    return builder_.coefficients(0, static_cast<uint32_t>(builder_.records().size()));
  }
  gpu::IcPush push() const override { return builder_.push(); }

  bool splat(const std::function<bool()>& keep_going) override {
    fault_phase("splat");
    return builder_.splat(true, mean_irradiance(builder_.records()), keep_going);
  }

  void resolve(const RenderAccumulators& acc, RenderResult& r) override;

 private:
  // The radiance splat's result per pixel (shared/rc_layout.h; all k_rc_not_served without
  // radiance records): where it serves a pixel, it replaces albedo / pi E and the path-traced rest.
  std::vector<glm::vec4> radiance_result() {
    const size_t pixels = size_t{options_.width} * options_.height;
    return radiance_ ? builder_.rc_result().download<glm::vec4>(ctx_, pixels)
                     : std::vector<glm::vec4>(pixels, glm::vec4(gpu::k_rc_not_served));
  }
  void count_radiance_pixels(const RenderAccumulators& acc, const std::vector<glm::vec4>& rc, RenderResult& r);

  static const IcSettings& checked(const IcSettings& s, bool glossy) {
    validate(s);
    if (glossy && s.cache_direct) {
      throw std::invalid_argument(
          "--ic-cache-direct needs a diffuse scene: the records hold irradiance, and this scene has glossy "
          "materials (whose direct light the cache cannot serve); leave it off");
    }
    return s;
  }

  vk::Context& ctx_;
  const RenderOptions& options_;
  gpu::FrameUniforms frame_;
  vk::TimingTable& timings_;
  bool glossy_;
  // The scene's features and its glossy materials decide which record kind the build makes
  // (record_kind_for): none when nothing reflects light (no record pipeline is made), radiance
  // records when some glossy material is served by them, else irradiance records.
  RadiancePlan plan_;
  const RecordKind* kind_;
  std::unique_ptr<RadianceTables> radiance_;
  CacheBuilder builder_;
  const vk::ComputePipeline* direct_ = nullptr;
};

void IcSteps::resolve(const RenderAccumulators& acc, RenderResult& r) {
  const IcSettings& s = options_.ic;
  const size_t pixels = size_t{options_.width} * options_.height;
  // Resolve: the direct pass's colour (direct light, and on glossy surfaces the indirect light of
  // the BSDF's rest) + albedo / pi * E. Where radiance records serve the pixel they give all its
  // indirect light: the direct pass's direct light alone goes in (its colour holds the path-traced
  // rest too when some other lobe needed it).
  std::vector<glm::vec4> direct_mean(pixels);
  const std::vector<glm::vec4> rc = radiance_result();
  for (size_t i = 0; i < pixels; ++i) {
    const std::vector<float>& base = gpu::rc_result_served(rc[i].w) ? r.direct : r.color;
    direct_mean[i] = glm::vec4(base[3 * i], base[3 * i + 1], base[3 * i + 2], 0.0f);
  }
  builder_.direct().upload(ctx_, std::span<const glm::vec4>(direct_mean));
  {
    const RecordKind& kind = kind_ ? *kind_ : irradiance_records();
    const vk::ComputePipeline& resolve = builder_.kernel(kind.resolve_kernel, kind.resolve_switches);
    gpu::IcPush p = builder_.push();
    p.direct_scale = 1.0f;
    const std::vector<vk::Binding> b = builder_.bindings();
    vk::CommandBatch batch(ctx_, "ic resolve", &timings_);
    batch.begin_pass("ic resolve");
    const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(resolve, pixels);
    batch.dispatch(resolve, std::span<const vk::Binding>(b), p, grid.x, grid.y);
    batch.end_pass();
    batch.submit_and_wait();
  }
  const std::vector<glm::vec4> image = builder_.image().download<glm::vec4>(ctx_, pixels);
  const std::vector<glm::vec4> result = builder_.result().download<glm::vec4>(ctx_, pixels);

  r.ic_irradiance.assign(3 * pixels, 0.0f);
  r.ic_coverage.assign(pixels, 0.0f);
  r.ic.surface_pixels = 0;
  r.ic.fallback_pixels = 0;
  for (size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) {
      r.color[3 * i + c] = image[i][c];
      r.indirect[3 * i + c] = image[i][c] - r.direct[3 * i + c];
    }
    if (std::bit_cast<uint32_t>(acc.normal_material[i].w) == gpu::k_no_hit) continue;
    for (int c = 0; c < 3; ++c) r.ic_irradiance[3 * i + c] = result[i][c];
    r.ic_coverage[i] = result[i].w;
    // Surfaces that reflect nothing never get records and never use E: they are not counted.
    const glm::vec4 a = acc.albedo_emission[i];
    if (gpu::reflects_nothing(glm::vec3(a))) continue;
    ++r.ic.surface_pixels;
    if (!(result[i].w > 0.0f)) ++r.ic.fallback_pixels;
  }
  if (s.cache_direct) {
    // No direct pass: "direct" is exactly what the resolve added for the pixel itself (the emission
    // of a front face, or the sky; cache_resolve.comp wrote it back), and "indirect" all the
    // reflected light the cache gave.
    const std::vector<glm::vec4> own = builder_.direct().download<glm::vec4>(ctx_, pixels);
    for (size_t i = 0; i < pixels; ++i)
      for (int c = 0; c < 3; ++c) {
        r.direct[3 * i + c] = own[i][c];
        r.indirect[3 * i + c] = r.color[3 * i + c] - own[i][c];
      }
  }
  r.ic_records = builder_.records();
  r.ic_overlay = record_overlay(r.color, frame_, builder_.push().accuracy, r.ic_records);
  r.rays += r.ic.gather_rays;
  if (glossy_) count_radiance_pixels(acc, rc, r);
  if (glossy_) add_pass_ms(r.host_passes, "rc orders", plan_.plan_ms);
  if (radiance_) add_pass_ms(r.host_passes, "rc tables", radiance_->tabulate_ms);
  for (const char* pass : {"ic coverage", "ic select", "ic records", "ic shape", "ic bin", "ic splat", "rc splat", "ic resolve"}) {
    const vk::PassTiming* t = timings_.find(pass);
    add_pass_time(r.passes, timings_, pass, t ? t->count : 0);
    if (t) r.ic_gpu_ms += t->total_ms;
  }
}

void IcSteps::count_radiance_pixels(const RenderAccumulators& acc, const std::vector<glm::vec4>& rc, RenderResult& r) {
  const size_t pixels = size_t{options_.width} * options_.height;
  r.ic.rc_order = builder_.rc_order();
  r.ic.rc_pixels = r.ic.rc_fallback_pixels = r.ic.rc_cut_pixels = r.ic.rc_traced_pixels = r.ic.rc_grazing_pixels = 0;
  std::vector<RcMaterialStats> per(plan_.material_order.size());
  for (size_t m = 0; m < per.size(); ++m)
    per[m] = {uint32_t(m), plan_.material_order[m], plan_.why_not[m], 0u, 0u, plan_.textured[m], plan_.roughness_lo[m],
              plan_.roughness_hi[m], plan_.shapes[m].min_roughness};
  // A served material's pixel whose tile holds no record at all gets neither records nor, when
  // the direct pass traced no rest, the path-traced rest: a fallback of the records, counted so.
  const bool rest_traced = (direct_flags() & gpu::k_sample_glossy_indirect) != 0u;
  for (size_t i = 0; i < pixels; ++i) {
    const uint32_t m = std::bit_cast<uint32_t>(acc.normal_material[i].w);
    if (m == gpu::k_no_hit || m >= plan_.material_order.size()) continue;
    const bool no_record = rc[i].w == gpu::k_rc_not_served && plan_.material_order[m] > 0 && !rest_traced;
    if (gpu::rc_result_served(rc[i].w) || no_record) {
      ++r.ic.rc_pixels;
      ++per[m].served_pixels;
      if (gpu::rc_result_cut(rc[i].w)) ++r.ic.rc_cut_pixels;
      else if (!(rc[i].w > 0.0f)) ++r.ic.rc_fallback_pixels;
    } else if (plan_.glossy[m]) {
      ++r.ic.rc_traced_pixels;
      ++per[m].traced_pixels;
      if (rc[i].w == gpu::k_rc_grazing) ++r.ic.rc_grazing_pixels;
    }
  }
  r.rc_materials.clear();
  for (size_t m = 0; m < per.size(); ++m)
    if (plan_.glossy[m]) r.rc_materials.push_back(per[m]);
  r.ic.rc_coefficient_bytes = uint64_t{r.ic.records} * builder_.coefficient_bytes_per_record();
  r.ic.rc_table_bytes = radiance_ ? radiance_->table_bytes + radiance_->tilt_bytes : 0u;
}

}  // namespace

std::unique_ptr<CacheSteps> make_ic_steps(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                                          const gpu::FrameUniforms& frame, RenderBuffers& buffers,
                                          const RenderOptions& options, vk::TimingTable& timings) {
  if ((tables.feature_mask & gpu::k_feature_media) != 0u)
    throw std::invalid_argument(
        "the preview's irradiance cache does not render participating media yet (icvk render --method ic does)");
  return std::make_unique<IcSteps>(ctx, pipelines, tables, frame, buffers, options, timings);
}

void render_ic(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables, const gpu::FrameUniforms& frame,
               RenderBuffers& buffers, const RenderOptions& options, uint64_t invocations, vk::TimingTable& timings,
               RenderAccumulators& acc, RenderResult& r, const RenderProgress& progress,
               const CacheProgress& cache_progress) {
  if ((tables.feature_mask & gpu::k_feature_media) != 0u) {
    render_volume_ic(ctx, pipelines, tables, frame, buffers, options, invocations, timings, acc, r, progress,
                     cache_progress);
    return;
  }
  const size_t pixels = size_t{options.width} * options.height;
  download_gbuffer(ctx, buffers, pixels, acc);
  IcSteps steps(ctx, pipelines, tables, frame, buffers, options, timings);
  uint32_t samples = 0;
  if (const vk::ComputePipeline* direct = steps.direct_pipeline()) {
    fault_phase("direct");
    samples = accumulate_samples(ctx, *direct, "direct", buffers, buffers.bindings(), options, invocations, timings, acc,
                                 r, progress, steps.direct_flags());
    add_pass_time(r.passes, timings, "direct", samples);
  } else {
    acc.color.assign(pixels, glm::dvec4(0.0));
    acc.direct.assign(pixels, glm::dvec4(0.0));
  }
  finish_images(acc, options.width, options.height, samples, r);  // colour and direct = the direct pass's mean, the AOVs
  if (r.interrupted) return;

  const auto cache_start = std::chrono::steady_clock::now();
  if (!steps.build(r, cache_progress)) r.interrupted = true;
  steps.splat({});
  steps.resolve(acc, r);
  // Once, here: the preview resolves every shown image and keeps its records as CacheRecords.
  r.ic_coefficients = steps.coefficients();
  r.ic_wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cache_start).count();
  r.samples_done = samples;
}

}  // namespace icvk
