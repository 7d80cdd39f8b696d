#include "ic/cache_builder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ic/cpu_cache.h"
#include "shared/pixel_tiles.h"
#include "shared/ic_common.h"
#include "shared/layout.h"

namespace icvk {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Records per submission: about a second of lavapipe work at 1024 rays each, so progress moves
// and no submission comes near the fence timeout.
constexpr uint32_t k_records_per_submission = 512;

// The record-budget search's first Hessian threshold: coarse enough that on the scenes measured
// (docs/hessian.md) it makes fewer records than any budget above the first level's grid.
constexpr float k_budget_first_error = 0.05f;

vk::Buffer storage(vk::Context& ctx, size_t bytes, const char* name) {
  return vk::Buffer(ctx, std::max<size_t>(bytes, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    vk::MemoryUse::DeviceLocal, name);
}

}  // namespace

const std::vector<VkDescriptorType>& CacheBuilder::binding_types() {
  static const std::vector<VkDescriptorType> types = [] {
    std::vector<VkDescriptorType> t(k_render_bindings.begin(), k_render_bindings.begin() + ICVK_BINDING_IC_SITES);
    t.resize(ICVK_IC_BINDING_COUNT, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    return t;
  }();
  return types;
}

CacheBuilder::CacheBuilder(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                           const gpu::FrameUniforms& frame, const RenderBuffers& buffers, const IcSettings& settings,
                           const gpu::IcPush& push, vk::TimingTable& timings)
    : ctx_(ctx),
      pipelines_(pipelines),
      tables_(tables),
      frame_(frame),
      buffers_(buffers),
      settings_(settings),
      push_(push),
      timings_(timings),
      scene_size_(2.0f * tables.scene_radius),
      pixels_(size_t{frame.width} * frame.height),
      // A pixel is a site at most once, so the image bounds the record count.
      capacity_(static_cast<uint32_t>(std::min<size_t>(settings.max_records, pixels_))),
      sites_(storage(ctx, size_t{capacity_} * sizeof(glm::uvec2), "ic sites")),
      records_gpu_(storage(ctx, size_t{capacity_} * sizeof(gpu::IcRecord), "ic records")),
      tile_ranges_(storage(ctx, 16, "ic tile ranges")),
      tile_entries_(storage(ctx, 16, "ic tile entries")),
      result_(image_buffer(ctx, pixels_, "ic result")),
      direct_(image_buffer(ctx, pixels_, "ic direct")),
      image_(image_buffer(ctx, pixels_, "ic image")) {
  // The record kernel keeps its strata in shared memory (Vulkan guarantees only 16 KB).
  // (and the lanes' luminance sums, a vec2 each)
  const uint32_t shared_bytes = gpu::k_ic_max_strata * 16u + gpu::k_ic_record_lanes * 8u;
  if (ctx.info().max_shared_memory < shared_bytes)
    throw std::runtime_error(ctx.info().name + " has " + std::to_string(ctx.info().max_shared_memory) +
                             " bytes of compute shared memory; the irradiance cache's record kernel needs " +
                             std::to_string(shared_bytes));
  const uint64_t record_bytes = uint64_t{capacity_} * sizeof(gpu::IcRecord);
  if (record_bytes > ctx.info().max_storage_buffer_range)
    throw std::runtime_error("the irradiance cache's " + std::to_string(capacity_) + " records need " +
                             std::to_string(record_bytes >> 20) + " MiB, more than a storage buffer may span on " +
                             ctx.info().name);
  if (settings.target_records > capacity_)
    throw std::invalid_argument("--ic-records " + std::to_string(settings.target_records) + " is more than this render can make (" +
                                std::to_string(capacity_) + ": one record per pixel at most, and --ic-max-records)");
  set_records({});
}

std::vector<vk::Binding> CacheBuilder::bindings() const {
  std::vector<vk::Binding> b = buffers_.bindings();
  b.resize(ICVK_BINDING_IC_SITES);
  b.push_back(vk::Binding::storage(sites_));
  b.push_back(vk::Binding::storage(records_gpu_));
  b.push_back(vk::Binding::storage(tile_ranges_));
  b.push_back(vk::Binding::storage(tile_entries_));
  b.push_back(vk::Binding::storage(result_));
  b.push_back(vk::Binding::storage(direct_));
  b.push_back(vk::Binding::storage(image_));
  return b;
}

void CacheBuilder::set_records(const std::vector<gpu::IcRecord>& records) {
  if (records.size() > capacity_) throw std::invalid_argument("more records than the cache holds");
  records_ = records;
  upload_records();
}

void CacheBuilder::upload_records() {
  if (!records_.empty()) records_gpu_.upload(ctx_, std::span<const gpu::IcRecord>(records_));
  bins_ = bin_records(frame_, push_.accuracy, records_);
  push_.tiles_x = bins_.tiles_x;
  const size_t range_bytes = bins_.offsets.size() * sizeof(uint32_t);
  if (tile_ranges_.size() < range_bytes) tile_ranges_ = storage(ctx_, range_bytes, "ic tile ranges");
  tile_ranges_.upload(ctx_, bins_.offsets.data(), range_bytes);
  const size_t entry_bytes = bins_.entries.size() * sizeof(uint32_t);
  if (entry_bytes > ctx_.info().max_storage_buffer_range)
    throw std::runtime_error("the irradiance cache's tile lists need " + std::to_string(entry_bytes >> 20) +
                             " MiB, more than a storage buffer may span on " + ctx_.info().name +
                             " (fewer records: a larger --ic-accuracy or --ic-min-px)");
  if (tile_entries_.size() < entry_bytes)
    tile_entries_ = storage(ctx_, std::min<uint64_t>(entry_bytes + entry_bytes / 2, ctx_.info().max_storage_buffer_range),
                            "ic tile entries");
  if (entry_bytes > 0) tile_entries_.upload(ctx_, bins_.entries.data(), entry_bytes);
}

void CacheBuilder::splat(bool with_value, const glm::vec3& fallback) {
  const vk::ComputePipeline& pipeline = render_pipeline(pipelines_, "passes/cache_splat", tables_.feature_mask,
                                                        binding_types(), sizeof(gpu::IcPush),
                                                        {{ICVK_SPEC_IC_SPLAT_VALUE, with_value ? 1u : 0u}});
  gpu::IcPush p = push_;
  p.fallback = glm::vec4(fallback, 0.0f);
  const std::vector<vk::Binding> b = bindings();
  const uint64_t invocations = gpu::tiled_invocations(frame_.width, frame_.height);
  vk::CommandBatch batch(ctx_, with_value ? "ic splat" : "ic coverage", &timings_);
  batch.begin_pass(with_value ? "ic splat" : "ic coverage");
  const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(pipeline, invocations);
  batch.dispatch(pipeline, std::span<const vk::Binding>(b), p, grid.x, grid.y);
  batch.end_pass();
  batch.submit_and_wait();
}

std::vector<gpu::IcRecord> CacheBuilder::compute_records(const std::vector<uint32_t>& sites, uint32_t level,
                                                         uint64_t* rays) {
  if (records_.size() + sites.size() > capacity_) throw std::invalid_argument("more sites than the cache holds");
  uint64_t traced = 0;
  std::vector<gpu::IcRecord> out = sample_records(sites, level, traced, {}, 0, 1);
  if (rays) *rays = traced;
  return out;
}

std::vector<gpu::IcRecord> CacheBuilder::sample_records(const std::vector<uint32_t>& sites, uint32_t level, uint64_t& rays,
                                                        const CacheProgress& progress, uint32_t level_index,
                                                        uint32_t levels) {
  const bool hessian = push_.metric == gpu::k_ic_metric_hessian;
  // Hessian records already made at these sites (earlier budget tries) are re-shaped, not traced.
  std::vector<uint32_t> trace;
  for (uint32_t site : sites)
    if (!hessian || !raw_by_site_.count(site)) trace.push_back(site);
  std::vector<gpu::IcRecord> traced_records = trace_records(trace, level, rays, progress, level_index, levels);
  if (hessian)
    for (const gpu::IcRecord& r : traced_records) raw_by_site_[r.site] = r;
  if (!hessian) return traced_records;
  std::vector<gpu::IcRecord> out;
  out.reserve(sites.size());
  for (uint32_t site : sites) {
    const auto it = raw_by_site_.find(site);
    if (it == raw_by_site_.end()) break;  // stopped early: the sites from here on have no record
    gpu::IcRecord r = shape_record(it->second, push_);
    // Traced in an earlier try, perhaps at another level: it belongs to this one now.
    r.level_flags = (r.level_flags & ~gpu::k_ic_level_mask) | (level & gpu::k_ic_level_mask);
    out.push_back(r);
  }
  return out;
}

std::vector<gpu::IcRecord> CacheBuilder::trace_records(const std::vector<uint32_t>& sites, uint32_t level, uint64_t& rays,
                                                       const CacheProgress& progress, uint32_t level_index,
                                                       uint32_t levels) {
  if (sites.empty()) return {};
  const vk::ComputePipeline& pipeline =
      render_pipeline(pipelines_, "passes/cache_sample", tables_.feature_mask, binding_types(), sizeof(gpu::IcPush),
                      {{ICVK_SPEC_IC_HESSIAN, push_.hessian}}, gpu::k_ic_record_lanes);
  const uint32_t first = static_cast<uint32_t>(records_.size());
  std::vector<glm::uvec2> site_pairs(sites.size());
  for (size_t i = 0; i < sites.size(); ++i) site_pairs[i] = glm::uvec2(sites[i], 0u);
  sites_.upload(ctx_, std::span<const glm::uvec2>(site_pairs), size_t{first} * sizeof(glm::uvec2));
  const std::vector<vk::Binding> b = bindings();
  uint32_t done = 0;
  while (done < sites.size()) {
    const uint32_t count = std::min<uint32_t>(k_records_per_submission, static_cast<uint32_t>(sites.size()) - done);
    gpu::IcPush p = push_;
    p.first = first + done;
    p.count = count;
    p.level = level;
    vk::CommandBatch batch(ctx_, "ic records", &timings_);
    batch.begin_pass("ic records");
    const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(pipeline, uint64_t{count} * gpu::k_ic_record_lanes);
    batch.dispatch(pipeline, std::span<const vk::Binding>(b), p, grid.x, grid.y);
    batch.end_pass();
    batch.submit_and_wait();
    done += count;
    const std::vector<glm::uvec2> traced = sites_.download<glm::uvec2>(ctx_, count, size_t{p.first} * sizeof(glm::uvec2));
    for (const glm::uvec2& r : traced) rays += r.y;
    if (progress && !progress(level_index, levels, first + done, rays)) break;
  }
  return records_gpu_.download<gpu::IcRecord>(ctx_, done, size_t{first} * sizeof(gpu::IcRecord));
}

bool CacheBuilder::build(const RenderAccumulators& g, IcStats& stats, std::vector<PassTime>& host_passes,
                         const CacheProgress& progress) {
  return settings_.target_records > 0 ? build_to_budget(g, stats, host_passes, progress)
                                      : build_once(g, stats, host_passes, progress);
}

bool CacheBuilder::build_to_budget(const RenderAccumulators& g, IcStats& stats, std::vector<PassTime>& host_passes,
                                   const CacheProgress& progress) {
  const std::vector<gpu::IcRecord> initial = records_;
  const uint32_t target = settings_.target_records;
  const auto within = [&](uint32_t made) {
    return std::fabs(double(made) / double(target) - 1.0) <= double(settings_.budget_tolerance);
  };
  std::vector<std::pair<float, uint32_t>> tried;
  uint64_t rays = 0;
  constexpr uint32_t k_max_tries = 12;
  // Hessian records are traced once per site over all tries, so the search starts coarse (few
  // records) and works up: each try then traces only the sites it adds. The split sphere traces
  // every try afresh and starts from the settings' a.
  const bool hessian = settings_.metric == IcMetric::Hessian;
  float knob = hessian ? k_budget_first_error : budget_knob(settings_);
  // One build at `k` from the initial records; the stats say which try it was.
  const auto build_at = [&](float k, uint32_t tries) {
    set_budget_knob(push_, settings_, k, scene_size_);
    set_records(initial);
    IcStats s;
    s.initial_records = stats.initial_records;
    s.gather_rays = rays;
    const bool finished = build_once(g, s, host_passes, progress);
    rays = s.gather_rays;
    s.budget_tries = tries;
    s.budget_knob = k;
    stats = s;
    return finished;
  };
  for (uint32_t attempt = 0;; ++attempt) {
    if (!build_at(knob, attempt + 1)) return false;
    const uint32_t made = static_cast<uint32_t>(records_.size() - initial.size());
    tried.emplace_back(knob, made);
    if (within(made)) return true;
    const float next = next_budget_knob(settings_, tried, target);
    const bool repeated = std::any_of(tried.begin(), tried.end(), [&](const auto& t) { return t.first == next; });
    // A try cut off by the record limit counts as one above the target: the search goes on.
    if (attempt + 1 >= k_max_tries || repeated) {
      // Out of tries, or the count cannot move further (the clamps hold it): keep the nearest
      // build and say so.
      const auto best = std::min_element(tried.begin(), tried.end(), [&](const auto& a, const auto& b) {
        return std::fabs(std::log(double(std::max(a.second, 1u)) / target)) <
               std::fabs(std::log(double(std::max(b.second, 1u)) / target));
      });
      std::fprintf(stderr, "icvk: the record budget %u was not reached within %.0f %% after %u builds; keeping %u records\n",
                   target, 100.0 * double(settings_.budget_tolerance), attempt + 1, best->second);
      return best->first == knob || build_at(best->first, attempt + 2);
    }
    knob = next;
  }
}

bool CacheBuilder::build_once(const RenderAccumulators& g, IcStats& stats, std::vector<PassTime>& host_passes,
                              const CacheProgress& progress) {
  const std::vector<uint32_t> spacings = level_spacings(settings_, frame_.width, frame_.height);
  const float threshold = coverage_threshold(settings_);
  const uint32_t levels = static_cast<uint32_t>(spacings.size());
  std::vector<glm::vec4> coverage(pixels_, glm::vec4(0.0f));
  std::vector<uint8_t> taken(pixels_, 0);
  stats.strata = ic_strata(settings_.rays);
  for (uint32_t level = 0; level < levels; ++level) {
    IcLevelStats ls;
    ls.spacing = spacings[level];
    if (!records_.empty()) {
      splat(false, glm::vec3(0.0f));
      coverage = result_.download<glm::vec4>(ctx_, pixels_);
    }
    Clock::time_point t0 = Clock::now();
    std::vector<uint32_t> sites = select_sites(frame_.width, frame_.height, ls.spacing, ls.spacing / 2, threshold, coverage,
                                               g.normal_material, g.albedo_emission, &taken, ls.candidates);
    const size_t room = capacity_ - records_.size();
    if (sites.size() > room) {
      sites.resize(room);
      stats.record_limit_reached = true;
    }
    add_pass_ms(host_passes, "ic select", ms_since(t0));
    bool stopped = false;
    if (!sites.empty()) {
      const std::vector<gpu::IcRecord> made = sample_records(sites, level, stats.gather_rays, progress, level, levels);
      records_.insert(records_.end(), made.begin(), made.end());
      ls.records = static_cast<uint32_t>(made.size());
      stopped = ls.records < sites.size();
      t0 = Clock::now();
      if (settings_.neighbor_clamp) neighbor_clamp(records_, scene_size_);
      add_pass_ms(host_passes, "ic neighbour clamp", ms_since(t0));
      t0 = Clock::now();
      upload_records();
      add_pass_ms(host_passes, "ic bin", ms_since(t0));
    }
    stats.levels.push_back(ls);
    stats.records = static_cast<uint32_t>(records_.size());
    if (stopped || (progress && !progress(level + 1, levels, static_cast<uint32_t>(records_.size()), stats.gather_rays)))
      return false;
    if (stats.record_limit_reached) break;
  }
  stats.neighbor_clamped = 0;
  for (const gpu::IcRecord& r : records_)
    if (r.level_flags & gpu::k_ic_record_neighbor_clamped) ++stats.neighbor_clamped;
  return true;
}

}  // namespace icvk
