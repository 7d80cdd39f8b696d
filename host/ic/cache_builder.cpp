#include "ic/cache_builder.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>

#include "shared/pixel_tiles.h"
#include "shared/ic_common.h"
#include "shared/layout.h"
#include "util/fault.h"

namespace icvk {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The record-budget search's first Hessian threshold: coarse enough that on the scenes measured
// (docs/hessian.md) it makes fewer records than any budget above the first level's grid.
constexpr float k_budget_first_error = 0.05f;

// Workgroup size of the build-step kernels (cache_select's per-workgroup counts assume it).
constexpr uint32_t k_step_lanes = ICVK_DEFAULT_LOCAL_SIZE_X;

// A slice budget's first guesses, before it has timed any slice of the work: a quarter of a
// 512 x 512 image's tiled invocations, and a few records.
constexpr uint64_t k_first_pixel_slice = 65536;
constexpr uint64_t k_first_record_slice = 8;
// Pixel slices are whole 8 x 8 tiles of tiled_pixel (shared/pixel_tiles.h).
constexpr uint64_t k_tile_invocations = 64;

// How often the host looks at the record kernel's progress during a level.
constexpr std::chrono::milliseconds k_progress_every{200};

vk::Buffer storage(vk::Context& ctx, size_t bytes, const char* name) {
  return vk::Buffer(ctx, std::max<size_t>(bytes, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                    vk::MemoryUse::DeviceLocal, name);
}

uint32_t div_up(uint64_t a, uint64_t b) { return static_cast<uint32_t>((a + b - 1) / b); }

}  // namespace

const std::vector<VkDescriptorType>& CacheBuilder::binding_types() const {
  // A diffuse scene's kernels keep the irradiance cache's layout: the radiance bindings exist only
  // for the radiance kind.
  static const auto types_up_to = [](uint32_t count) {
    std::vector<VkDescriptorType> t(k_render_bindings.begin(), k_render_bindings.begin() + ICVK_BINDING_IC_SITES);
    t.resize(count, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    return t;
  };
  static const std::vector<VkDescriptorType> irradiance = types_up_to(ICVK_IC_BINDING_COUNT);
  static const std::vector<VkDescriptorType> radiance = types_up_to(ICVK_RC_BINDING_COUNT);
  return radiance_ ? radiance : irradiance;
}

CacheBuilder::CacheBuilder(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                           const gpu::FrameUniforms& frame, const RenderBuffers& buffers, const IcSettings& settings,
                           const gpu::IcPush& push, vk::TimingTable& timings, const RecordKind& kind,
                           const RadianceTables* radiance)
    : ctx_(ctx),
      pipelines_(pipelines),
      tables_(tables),
      kind_(kind),
      radiance_(kind.reflect_kernel ? radiance : nullptr),
      rc_order_(radiance_ ? radiance_->order : 0u),
      coefficient_floats_(size_t{rc_order_} * rc_order_ * kind.coefficient_bytes / sizeof(float)),
      frame_(frame),
      buffers_(buffers),
      settings_(settings),
      push_(push),
      timings_(timings),
      scene_size_(2.0f * tables.scene_radius),
      pixels_(size_t{frame.width} * frame.height),
      // A pixel is a site at most once, so the image bounds the record count; radiance records
      // also stop where their coefficients would outgrow a storage buffer (order 8 on lavapipe:
      // about 35,000 records, where 256^2 pixels would need 240 MiB); the build then reports the
      // record limit as reached.
      capacity_(static_cast<uint32_t>(std::min<uint64_t>(
          std::min<uint64_t>(settings.max_records, pixels_),
          coefficient_floats_ ? ctx.info().max_storage_buffer_range / (coefficient_floats_ * sizeof(float)) : UINT32_MAX))),
      tiles_x_(div_up(frame.width, gpu::k_ic_tile_size)),
      tiles_y_(div_up(frame.height, gpu::k_ic_tile_size)),
      sites_(storage(ctx, size_t{capacity_} * sizeof(glm::uvec4), "ic sites")),
      records_gpu_(storage(ctx, size_t{capacity_} * sizeof(gpu::IcRecord), "ic records")),
      tile_ranges_(storage(ctx, (size_t{tiles_x_} * tiles_y_ + 1) * sizeof(uint32_t), "ic tile ranges")),
      result_(image_buffer(ctx, pixels_, "ic result")),
      direct_(image_buffer(ctx, pixels_, "ic direct")),
      image_(image_buffer(ctx, pixels_, "ic image")),
      // Host-visible: the host polls `done` and sets `cancel` while a level runs.
      counters_(ctx, sizeof(gpu::IcCounters),
                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                vk::MemoryUse::Readback, "ic counters"),
      taken_(storage(ctx, pixels_ * sizeof(uint32_t), "ic taken")),
      memo_(storage(ctx, pixels_ * sizeof(uint32_t), "ic memo")),
      select_(storage(ctx, pixels_ * sizeof(uint32_t), "ic select bits")),
      groups_(storage(ctx, size_t{div_up(pixels_, k_step_lanes)} * sizeof(glm::uvec4), "ic select groups")),
      tile_rects_(storage(ctx, size_t{capacity_} * sizeof(glm::uvec4), "ic tile rects")),
      tile_cursor_(storage(ctx, size_t{tiles_x_} * tiles_y_ * sizeof(uint32_t), "ic tile cursors")) {
  // The record kernel keeps its strata in shared memory (Vulkan guarantees only 16 KB).
  // (and the lanes' luminance sums, a vec2 each)
  const uint32_t shared_bytes = gpu::k_ic_max_strata * 16u + gpu::k_ic_record_lanes * 8u;
  if (ctx.info().max_shared_memory < shared_bytes)
    throw std::runtime_error(ctx.info().name + " has " + std::to_string(ctx.info().max_shared_memory) +
                             " bytes of compute shared memory; the irradiance cache's record kernel needs " +
                             std::to_string(shared_bytes));
  if (kind_.reflect_kernel && !radiance_) throw std::invalid_argument("radiance records need their tables (RadianceTables)");
  if (radiance_ && rc_order_ == 0) throw std::invalid_argument("radiance records need an order of at least 1");
  const uint64_t record_bytes = uint64_t{capacity_} * kind_.record_bytes;
  if (record_bytes > ctx.info().max_storage_buffer_range)
    throw std::runtime_error("the irradiance cache's " + std::to_string(capacity_) + " records need " +
                             std::to_string(record_bytes >> 20) + " MiB, more than a storage buffer may span on " +
                             ctx.info().name);
  if (settings.target_records > capacity_)
    throw std::invalid_argument("--ic-records " + std::to_string(settings.target_records) + " is more than this render can make (" +
                                std::to_string(capacity_) +
                                ": one record per pixel at most, --ic-max-records, and for radiance records the "
                                "coefficients a storage buffer holds)");
  // The budget search keeps Hessian records raw per site, a site traced once over its tries: at
  // most one raw record per pixel, as far as a storage buffer reaches. Radiance records trace
  // every try afresh, as split-sphere records do: a memo of their coefficients would take order^2
  // x 60 bytes per pixel (1 GiB at 512^2 and order 8).
  const bool use_memo = settings.target_records > 0 && kind_.needs_shape(push_) && !radiance_;
  if (radiance_) {
    // Within a storage buffer's span: the capacity is bounded so.
    coefficients_ = storage(ctx, uint64_t{capacity_} * coefficient_floats_ * sizeof(float), "rc coefficients");
    rc_result_ = image_buffer(ctx, pixels_, "rc result");
  }
  raw_capacity_ = use_memo ? static_cast<uint32_t>(std::min<uint64_t>(pixels_, ctx.info().max_storage_buffer_range / kind_.record_bytes))
                       : 0u;
  raw_ = storage(ctx, size_t{raw_capacity_} * kind_.record_bytes, "ic raw records");
  // Tile lists: room for every record in a few tiles; bin_all grows it when a build needs more.
  const uint64_t entries = std::min<uint64_t>(std::max<uint64_t>(uint64_t{capacity_} * 4u, 1u << 16),
                                              ctx.info().max_storage_buffer_range / sizeof(uint32_t));
  tile_entries_ = storage(ctx, entries * sizeof(uint32_t), "ic tile entries");
  vk::CommandBatch clear(ctx_, "ic clear");
  clear.fill_buffer(memo_, 0u);
  clear.submit_and_wait();
  write_counters(gpu::IcCounters{});
  set_records(std::vector<gpu::IcRecord>{});
}

std::vector<vk::Binding> CacheBuilder::bindings() const {
  std::vector<vk::Binding> b = buffers_.bindings();
  b.resize(ICVK_BINDING_IC_SITES);
  for (const vk::Buffer* buffer : {&sites_, &records_gpu_, &tile_ranges_, &tile_entries_, &result_, &direct_, &image_,
                                   &counters_, &taken_, &memo_, &select_, &groups_, &raw_, &tile_rects_, &tile_cursor_})
    b.push_back(vk::Binding::storage(*buffer));
  if (radiance_)
    for (const vk::Buffer* buffer : {&coefficients_, &radiance_->materials, &radiance_->texels, &radiance_->tilts, &rc_result_})
      b.push_back(vk::Binding::storage(*buffer));
  return b;
}

const vk::ComputePipeline& CacheBuilder::kernel(const char* shader, uint32_t switches,
                                                const std::vector<vk::SpecConstant>& extra, uint32_t push_size,
                                                uint32_t local_size) const {
  std::vector<vk::SpecConstant> constants = extra;
  if (radiance_) constants.push_back({ICVK_SPEC_RC_ORDER, rc_order_});
  return render_pipeline(pipelines_, shader, KernelSwitches{tables_.feature_mask, push_.flags, switches, push_.metric},
                         binding_types(), push_size, constants, local_size);
}

gpu::IcCounters CacheBuilder::counters() const {
  gpu::IcCounters c;
  counters_.download(ctx_, &c, sizeof c);
  return c;
}

void CacheBuilder::write_counters(const gpu::IcCounters& c) { counters_.upload(ctx_, &c, sizeof c); }

std::vector<gpu::IcRecord> CacheBuilder::download_records(uint32_t count) const {
  return records_gpu_.download<gpu::IcRecord>(ctx_, count);
}

void CacheBuilder::set_knob(float knob) { set_budget_knob(push_, settings_, knob, scene_size_); }

void CacheBuilder::set_records(const std::vector<gpu::IcRecord>& records) {
  if (records.size() > capacity_) throw std::invalid_argument("more records than the cache holds");
  records_ = records;
  if (!records_.empty()) records_gpu_.upload(ctx_, std::span<const gpu::IcRecord>(records_));
  gpu::IcCounters c{};
  c.records = static_cast<uint32_t>(records_.size());
  c.raw = raw_capacity_ > 0 ? counters().raw : 0u;  // the memo outlives the budget search's tries
  c.entries_capacity = static_cast<uint32_t>(tile_entries_.size() / sizeof(uint32_t));
  write_counters(c);
  bin_all();
}

void CacheBuilder::set_records(const CacheRecords& records) {
  if (records.rc_order != rc_order_) {
    const auto what = [](uint32_t order) {
      return order ? "radiance records of order " + std::to_string(order) : std::string("irradiance records");
    };
    throw std::invalid_argument((records.source.empty() ? std::string("the records given") : records.source + ": its records") +
                                " are " + what(records.rc_order) + ", and this render's cache makes " +
                                what(rc_order_) +
                                " (make them again with this render's --rc-order, or --no-radiance-cache for "
                                "irradiance records)");
  }
  const size_t floats = records.size() * coefficient_floats_;
  if (records.coefficients.size() != floats)
    throw std::invalid_argument(std::to_string(records.size()) + " radiance records need " + std::to_string(floats) +
                                " coefficient floats, given " + std::to_string(records.coefficients.size()));
  if (records.size() > capacity_) throw std::invalid_argument("more records than the cache holds");
  if (floats) coefficients_.upload(ctx_, std::span<const float>(records.coefficients));
  set_records(records.records);
}

CacheRecords CacheBuilder::cache_records() const {
  CacheRecords c;
  c.records = records_;
  c.rc_order = rc_order_;
  c.coefficients = coefficients(0, static_cast<uint32_t>(records_.size()));
  return c;
}

gpu::IcStepPush CacheBuilder::step_push(const Level& level) const {
  gpu::IcStepPush p{};
  p.spacing = level.spacing;
  p.offset = level.offset;
  p.grid_x = level.grid_x;
  p.grid_count = level.points();
  p.threshold = coverage_threshold(settings_);
  p.capacity = capacity_;
  p.raw_capacity = raw_capacity_;
  p.groups = div_up(level.points(), k_step_lanes);
  p.max_groups_x = ctx_.info().max_workgroup_count[0];
  p.tiles_x = tiles_x_;
  p.tiles_y = tiles_y_;
  p.accuracy = push_.accuracy;
  return p;
}

// ---- The steps of a level ----

void CacheBuilder::record_coverage(vk::CommandBatch& batch, uint64_t first, uint64_t count) {
  gpu::IcPush p = push_;
  p.tiles_x = tiles_x_;
  p.dispatch_first = static_cast<uint32_t>(first);
  const vk::ComputePipeline& pipeline =
      kernel(kind_.interpolate_kernel, kind_.interpolate_switches, {{ICVK_SPEC_IC_SPLAT_VALUE, 0u}});
  const std::vector<vk::Binding> b = bindings();
  batch.begin_pass("ic coverage");
  const uint64_t all = gpu::tiled_invocations(frame_.width, frame_.height);
  const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(pipeline, count > 0 ? count : all);
  batch.dispatch(pipeline, std::span<const vk::Binding>(b), p, grid.x, grid.y);
  batch.end_pass();
  batch.barrier();
}

void CacheBuilder::record_select_sites(vk::CommandBatch& batch, const Level& level) {
  const gpu::IcStepPush p = step_push(level);
  const std::vector<vk::Binding> b = bindings();
  const vk::ComputePipeline& count =
      kernel(kind_.select_kernel, 0u, {{ICVK_SPEC_IC_STEP, 0u}, {ICVK_SPEC_IC_MEMO, memo()}}, sizeof p, k_step_lanes);
  const vk::ComputePipeline& scan = kernel("passes/cache_scan", 0u, {{ICVK_SPEC_IC_STEP, 0u}}, sizeof p, k_step_lanes);
  const vk::ComputePipeline& scatter =
      kernel(kind_.select_kernel, 0u, {{ICVK_SPEC_IC_STEP, 1u}, {ICVK_SPEC_IC_MEMO, memo()}}, sizeof p, k_step_lanes);
  batch.begin_pass("ic select");
  const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(count, uint64_t{p.groups} * k_step_lanes);
  batch.dispatch(count, std::span<const vk::Binding>(b), p, grid.x, grid.y);
  batch.barrier();
  batch.dispatch(scan, std::span<const vk::Binding>(b), p, 1u);
  batch.barrier();
  batch.dispatch(scatter, std::span<const vk::Binding>(b), p, grid.x, grid.y);
  batch.end_pass();
  batch.barrier();
}

void CacheBuilder::record_sample(vk::CommandBatch& batch, const Level& level, uint32_t first, uint32_t count) {
  gpu::IcPush p = push_;
  p.level = level.index;
  p.dispatch_first = first;
  const vk::ComputePipeline& pipeline =
      kernel(kind_.sample_kernel, kind_.sample_switches,
             {{ICVK_SPEC_IC_HESSIAN, push_.hessian}, {ICVK_SPEC_IC_MEMO, memo()}, {ICVK_SPEC_IC_REFINE, refine()}}, sizeof(gpu::IcPush),
             kind_.sample_lanes);
  const std::vector<vk::Binding> b = bindings();
  batch.begin_pass("ic records");
  if (count == 0) {
    batch.dispatch_indirect(pipeline, std::span<const vk::Binding>(b), p, counters_, offsetof(gpu::IcCounters, sample_groups));
  } else {
    const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(pipeline, uint64_t{count} * kind_.sample_lanes);
    batch.dispatch(pipeline, std::span<const vk::Binding>(b), p, grid.x, grid.y);
  }
  batch.end_pass();
  batch.barrier();
}

void CacheBuilder::record_shape(vk::CommandBatch& batch, const Level& level) {
  gpu::IcPush p = push_;
  p.level = level.index;
  const vk::ComputePipeline& pipeline =
      kernel(kind_.shape_kernel, kind_.shape_switches, {{ICVK_SPEC_IC_MEMO, memo()}});
  const std::vector<vk::Binding> b = bindings();
  batch.begin_pass("ic shape");
  const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(pipeline, std::min(level.points(), capacity_));
  batch.dispatch(pipeline, std::span<const vk::Binding>(b), p, grid.x, grid.y);
  batch.end_pass();
  batch.barrier();
}

void CacheBuilder::record_bin(vk::CommandBatch& batch, uint32_t max_records) {
  gpu::IcStepPush p = step_push(Level{});
  const std::vector<vk::Binding> b = bindings();
  const vk::ComputePipeline& count = kernel(kind_.bin_kernel, 0u, {{ICVK_SPEC_IC_STEP, 0u}}, sizeof p, k_step_lanes);
  const vk::ComputePipeline& scan = kernel("passes/cache_scan", 0u, {{ICVK_SPEC_IC_STEP, 1u}}, sizeof p, k_step_lanes);
  const vk::ComputePipeline& fill = kernel(kind_.bin_kernel, 0u, {{ICVK_SPEC_IC_STEP, 1u}}, sizeof p, k_step_lanes);
  const vk::ComputePipeline& sort = kernel(kind_.bin_kernel, 0u, {{ICVK_SPEC_IC_STEP, 2u}}, sizeof p, k_step_lanes);
  batch.begin_pass("ic bin");
  batch.fill_buffer(tile_cursor_, 0u);
  batch.barrier();
  const vk::CommandBatch::GroupGrid per_record = batch.groups_2d_for(count, std::max(max_records, 1u));
  batch.dispatch(count, std::span<const vk::Binding>(b), p, per_record.x, per_record.y);
  batch.barrier();
  batch.dispatch(scan, std::span<const vk::Binding>(b), p, 1u);
  batch.barrier();
  batch.dispatch(fill, std::span<const vk::Binding>(b), p, per_record.x, per_record.y);
  batch.barrier();
  const vk::CommandBatch::GroupGrid per_tile = batch.groups_2d_for(sort, uint64_t{tiles_x_} * tiles_y_);
  batch.dispatch(sort, std::span<const vk::Binding>(b), p, per_tile.x, per_tile.y);
  batch.end_pass();
  batch.barrier();
}

void CacheBuilder::bin_all() {
  for (;;) {
    const uint32_t records = counters().records;
    vk::CommandBatch batch(ctx_, "ic bin", &timings_);
    record_bin(batch, records);
    batch.submit_and_wait();
    gpu::IcCounters c = counters();
    if (c.entries <= c.entries_capacity) return;
    // More entries than the lists hold: grow them (by half again) and bin once more.
    const uint64_t bytes = (uint64_t{c.entries} + c.entries / 2) * sizeof(uint32_t);
    if (uint64_t{c.entries} * sizeof(uint32_t) > ctx_.info().max_storage_buffer_range)
      throw std::runtime_error("the irradiance cache's tile lists need " + std::to_string((uint64_t{c.entries} * 4) >> 20) +
                               " MiB, more than a storage buffer may span on " + ctx_.info().name +
                               " (fewer records: a larger --ic-accuracy or --ic-min-px)");
    tile_entries_ = storage(ctx_, std::min<uint64_t>(bytes, ctx_.info().max_storage_buffer_range), "ic tile entries");
    c.entries_capacity = static_cast<uint32_t>(tile_entries_.size() / sizeof(uint32_t));
    write_counters(c);
  }
}

TileBins CacheBuilder::bins() const {
  TileBins b;
  b.tiles_x = tiles_x_;
  b.tiles_y = tiles_y_;
  b.offsets = tile_ranges_.download<uint32_t>(ctx_, size_t{tiles_x_} * tiles_y_ + 1);
  b.entries = tile_entries_.download<uint32_t>(ctx_, b.offsets.back());
  return b;
}

bool CacheBuilder::splat(bool with_value, const glm::vec3& fallback, const std::function<bool()>& keep_going) {
  gpu::IcPush p = push_;
  p.tiles_x = tiles_x_;
  p.fallback = glm::vec4(fallback, 0.0f);
  const vk::ComputePipeline& pipeline =
      kernel(kind_.interpolate_kernel, kind_.interpolate_switches, {{ICVK_SPEC_IC_SPLAT_VALUE, with_value ? 1u : 0u}});
  const std::vector<vk::Binding> b = bindings();
  const char* name = with_value ? "ic splat" : "ic coverage";
  const uint64_t all = gpu::tiled_invocations(frame_.width, frame_.height);
  const SliceBudget whole;
  const SliceBudget& budget = budget_ ? *budget_ : whole;
  for (uint64_t first = 0; first < all;) {
    const uint64_t n = budget.next(name, all - first, k_tile_invocations, k_first_pixel_slice);
    p.dispatch_first = static_cast<uint32_t>(first);
    vk::CommandBatch batch(ctx_, name, &timings_);
    batch.begin_pass(name);
    const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(pipeline, n);
    batch.dispatch(pipeline, std::span<const vk::Binding>(b), p, grid.x, grid.y);
    batch.end_pass();
    if (with_value && kind_.reflect_kernel) {
      // The same pixels' reflected light (it reads the records, not the splat's result).
      const vk::ComputePipeline& reflect =
          kernel(kind_.reflect_kernel, kind_.interpolate_switches,
                 {{ICVK_SPEC_RC_MIN_VIEW_COS, std::bit_cast<uint32_t>(settings_.rc_min_view_cos)}});
      batch.begin_pass("rc splat");
      batch.dispatch(reflect, std::span<const vk::Binding>(b), p, grid.x, grid.y);
      batch.end_pass();
    }
    submit_slice(batch, name, n);
    first += n;
    if (first < all && keep_going && !keep_going()) return false;
  }
  return true;
}

void CacheBuilder::submit_slice(vk::CommandBatch& batch, const char* work, uint64_t units) {
  const Clock::time_point t0 = Clock::now();
  batch.submit_and_wait();
  if (budget_) budget_->timed(work, units, ms_since(t0));
}

std::vector<gpu::IcRecord> CacheBuilder::compute_records(const std::vector<uint32_t>& sites, uint32_t level,
                                                         uint64_t* rays) {
  const uint32_t first = static_cast<uint32_t>(records_.size());
  if (first + sites.size() > capacity_) throw std::invalid_argument("more sites than the cache holds");
  if (sites.empty()) return {};
  std::vector<glm::uvec4> s(sites.size());
  for (size_t i = 0; i < sites.size(); ++i) s[i] = glm::uvec4(sites[i], first + i, 0u, gpu::k_ic_site_trace);
  sites_.upload(ctx_, std::span<const glm::uvec4>(s), size_t{first} * sizeof(glm::uvec4));
  const gpu::IcCounters saved = counters();
  gpu::IcCounters c = saved;
  c.level_first = first;
  c.level_sites = static_cast<uint32_t>(sites.size());
  c.cancel = 0;
  write_counters(c);
  // Raw records, then shaped in place: the memo is the budget search's, not used here.
  gpu::IcPush p = push_;
  p.level = level;
  const std::vector<vk::Binding> b = bindings();
  {
    const vk::ComputePipeline& sample = kernel(kind_.sample_kernel, kind_.sample_switches,
                                               {{ICVK_SPEC_IC_HESSIAN, push_.hessian}, {ICVK_SPEC_IC_MEMO, 0u}, {ICVK_SPEC_IC_REFINE, refine()}},
                                               sizeof(gpu::IcPush), kind_.sample_lanes);
    vk::CommandBatch batch(ctx_, "ic records", &timings_);
    batch.begin_pass("ic records");
    const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(sample, uint64_t{c.level_sites} * kind_.sample_lanes);
    batch.dispatch(sample, std::span<const vk::Binding>(b), p, grid.x, grid.y);
    batch.end_pass();
    if (kind_.needs_shape(push_)) {
      batch.barrier();
      const vk::ComputePipeline& shape = kernel(kind_.shape_kernel, kind_.shape_switches, {{ICVK_SPEC_IC_MEMO, 0u}});
      batch.begin_pass("ic shape");
      const vk::CommandBatch::GroupGrid g = batch.groups_2d_for(shape, c.level_sites);
      batch.dispatch(shape, std::span<const vk::Binding>(b), p, g.x, g.y);
      batch.end_pass();
    }
    batch.submit_and_wait();
  }
  write_counters(saved);
  if (rays) {
    *rays = 0;
    for (const glm::uvec4& r : sites_.download<glm::uvec4>(ctx_, sites.size(), size_t{first} * sizeof(glm::uvec4))) *rays += r.z;
  }
  return records_gpu_.download<gpu::IcRecord>(ctx_, sites.size(), size_t{first} * sizeof(gpu::IcRecord));
}

// ---- The level loop ----

bool CacheBuilder::build(IcStats& stats, std::vector<PassTime>& host_passes, const CacheProgress& progress) {
  return settings_.target_records > 0 ? build_to_budget(*this, stats, host_passes, progress)
                                      : build_levels(stats, host_passes, progress);
}

bool CacheBuilder::build_levels(IcStats& stats, std::vector<PassTime>& host_passes, const CacheProgress& progress) {
  const std::vector<uint32_t> spacings = level_spacings(settings_, frame_.width, frame_.height);
  const uint32_t levels = static_cast<uint32_t>(spacings.size());
  stats.strata = ic_strata(settings_.rays);
  {
    vk::CommandBatch clear(ctx_, "ic clear");
    clear.fill_buffer(taken_, 0u);  // a pixel is a site once per build
    clear.submit_and_wait();
  }
  volatile gpu::IcCounters* live = static_cast<volatile gpu::IcCounters*>(counters_.mapped_data());
  uint32_t before = counters().records;  // records before the level (then each level's readback)
  for (uint32_t index = 0; index < levels; ++index) {
    fault_phase("level");
    Level level;
    level.index = index;
    level.spacing = spacings[index];
    level.offset = level.spacing / 2;
    level.grid_x = level.offset < frame_.width ? div_up(frame_.width - level.offset, level.spacing) : 0u;
    level.grid_y = level.offset < frame_.height ? div_up(frame_.height - level.offset, level.spacing) : 0u;
    // The whole level in one submission; the host only watches the record count while it runs.
    // With a slice budget, in submissions of about the budget, with the progress asked between them.
    bool stop = false;
    if (budget_) {
      bool selected = false;
      const auto keep_going = [&] {
        return !progress || progress(index, levels, before + (live ? live->done : 0u), stats.gather_rays);
      };
      stop = !run_level_sliced(level, keep_going, selected);
      if (stop && !selected) {  // stopped in the coverage pass: the level made nothing
        records_ = download_records(before);
        stats.records = before;
        return false;
      }
    } else {
      vk::CommandBatch batch(ctx_, "ic level " + std::to_string(index), &timings_);
      record_coverage(batch);
      record_select_sites(batch, level);
      record_sample(batch, level);
      if (kind_.needs_shape(push_)) record_shape(batch, level);
      record_bin(batch, std::min(capacity_, before + level.points()));
      const auto poll = [&] {
        if (!progress || !live || stop) return;
        if (!progress(index, levels, before + live->done, stats.gather_rays)) {
          stop = true;
          live->cancel = 1u;  // records not yet started are skipped
        }
      };
      batch.submit_and_wait(vk::default_gpu_timeout(), poll, k_progress_every);
    }
    const Clock::time_point t0 = Clock::now();
    gpu::IcCounters c = counters();
    if (c.raw_overflow)
      throw std::runtime_error("the record budget search's memo holds " + std::to_string(raw_capacity_) +
                               " raw records, and this search needs more (a smaller image or --ic-records)");
    if (c.entries > c.entries_capacity) bin_all();
    IcLevelStats ls;
    ls.spacing = level.spacing;
    ls.candidates = c.level_candidates;
    ls.records = c.level_sites;
    if (c.level_sites > 0)
      for (const glm::uvec4& s :
           sites_.download<glm::uvec4>(ctx_, c.level_sites, size_t{c.level_first} * sizeof(glm::uvec4)))
        stats.gather_rays += s.z;
    if (c.limit_reached) stats.record_limit_reached = true;
    add_pass_ms(host_passes, "ic level readback", ms_since(t0));
    if (stop || c.cancel) {
      keep_finished_records(c);
      ls.records = static_cast<uint32_t>(records_.size()) - c.level_first;
      stats.levels.push_back(ls);
      stats.records = static_cast<uint32_t>(records_.size());
      return false;
    }
    if (settings_.neighbor_clamp && c.level_sites > 0) {
      // On the host: an exact grid search (cache_build_steps.h), then the lists binned again.
      const Clock::time_point t1 = Clock::now();
      records_ = download_records(c.records);
      neighbor_clamp(records_, scene_size_);
      records_gpu_.upload(ctx_, std::span<const gpu::IcRecord>(records_));
      add_pass_ms(host_passes, "ic neighbour clamp", ms_since(t1));
      bin_all();
    }
    stats.levels.push_back(ls);
    stats.records = c.records;
    before = c.records;
    if (level_hook_) {
      records_ = download_records(c.records);
      if (!level_hook_(index + 1, levels)) return false;
    }
    if (progress && !progress(index + 1, levels, c.records, stats.gather_rays)) {
      records_ = download_records(c.records);
      return false;
    }
    if (c.limit_reached) break;
  }
  records_ = download_records(before);
  stats.records = static_cast<uint32_t>(records_.size());
  stats.neighbor_clamped = 0;
  for (const gpu::IcRecord& r : records_)
    if (r.level_flags & gpu::k_ic_record_neighbor_clamped) ++stats.neighbor_clamped;
  return true;
}

bool CacheBuilder::run_level_sliced(const Level& level, const std::function<bool()>& keep_going, bool& selected) {
  selected = false;
  const uint64_t invocations = gpu::tiled_invocations(frame_.width, frame_.height);
  for (uint64_t first = 0; first < invocations;) {
    const uint64_t n = budget_->next("ic coverage", invocations - first, k_tile_invocations, k_first_pixel_slice);
    vk::CommandBatch batch(ctx_, "ic coverage", &timings_);
    record_coverage(batch, first, n);
    submit_slice(batch, "ic coverage", n);
    first += n;
    if (!keep_going()) return false;
  }
  {
    vk::CommandBatch batch(ctx_, "ic select", &timings_);
    record_select_sites(batch, level);
    batch.submit_and_wait();
  }
  selected = true;
  const uint32_t sites = counters().level_sites;
  bool stopped = false;
  for (uint32_t first = 0; first < sites;) {
    const uint32_t n = static_cast<uint32_t>(budget_->next("ic records", sites - first, 1, k_first_record_slice));
    vk::CommandBatch batch(ctx_, "ic records", &timings_);
    record_sample(batch, level, first, n);
    submit_slice(batch, "ic records", n);
    first += n;
    if (first < sites && !keep_going()) {
      stopped = true;
      break;
    }
  }
  // Shaped and binned whether or not it was stopped: the finished records are kept (as after a
  // cancel within one submission).
  vk::CommandBatch batch(ctx_, "ic bin", &timings_);
  if (kind_.needs_shape(push_)) record_shape(batch, level);
  const gpu::IcCounters c = counters();
  record_bin(batch, std::min(capacity_, c.level_first + c.level_sites));
  batch.submit_and_wait();
  return !stopped;
}

void CacheBuilder::keep_finished_records(const gpu::IcCounters& c) {
  std::vector<gpu::IcRecord> kept = download_records(c.level_first);
  const std::vector<gpu::IcRecord> level = records_gpu_.download<gpu::IcRecord>(
      ctx_, c.level_sites, size_t{c.level_first} * sizeof(gpu::IcRecord));
  const std::vector<glm::uvec4> sites =
      sites_.download<glm::uvec4>(ctx_, c.level_sites, size_t{c.level_first} * sizeof(glm::uvec4));
  // Radiance records' coefficients move with their records.
  std::vector<float> coefficients;
  const std::vector<float> level_coefficients = radiance_ ? this->coefficients(c.level_first, c.level_sites) : std::vector<float>{};
  for (size_t i = 0; i < level.size(); ++i)
    if (sites[i].w & gpu::k_ic_site_made) {
      kept.push_back(level[i]);
      if (radiance_)
        coefficients.insert(coefficients.end(), level_coefficients.begin() + i * coefficient_floats_,
                            level_coefficients.begin() + (i + 1) * coefficient_floats_);
    }
  if (!coefficients.empty())
    coefficients_.upload(ctx_, std::span<const float>(coefficients), size_t{c.level_first} * coefficient_floats_ * sizeof(float));
  set_records(kept);
}

std::vector<float> CacheBuilder::coefficients(uint32_t first, uint32_t count) const {
  if (!radiance_ || count == 0) return {};
  return coefficients_.download<float>(ctx_, size_t{count} * coefficient_floats_, size_t{first} * coefficient_floats_ * sizeof(float));
}

// ---- The record budget ----

bool build_to_budget(CacheBuilder& builder, IcStats& stats, std::vector<PassTime>& host_passes,
                     const CacheProgress& progress) {
  const IcSettings& settings = builder.settings();
  const std::vector<gpu::IcRecord> initial = builder.records();
  const uint32_t target = settings.target_records;
  const auto within = [&](uint32_t made) {
    return std::fabs(double(made) / double(target) - 1.0) <= double(settings.budget_tolerance);
  };
  std::vector<std::pair<float, uint32_t>> tried;
  uint64_t rays = 0;
  constexpr uint32_t k_max_tries = 12;
  // Hessian records are traced once per site over all tries, so the search starts coarse (few
  // records) and works up: each try then traces only the sites it adds. The split sphere (and
  // radiance records, any metric) traces every try afresh; the split sphere starts from the
  // settings' a.
  const bool hessian = settings.metric == IcMetric::Hessian;
  float knob = hessian ? k_budget_first_error : budget_knob(settings);
  // One build at `k` from the initial records; the stats say which try it was.
  const auto build_at = [&](float k, uint32_t tries) {
    builder.set_knob(k);
    builder.set_records(initial);
    IcStats s;
    s.initial_records = stats.initial_records;
    s.gather_rays = rays;
    const bool finished = builder.build_levels(s, host_passes, progress);
    rays = s.gather_rays;
    s.budget_tries = tries;
    s.budget_knob = k;
    stats = s;
    return finished;
  };
  for (uint32_t attempt = 0;; ++attempt) {
    if (!build_at(knob, attempt + 1)) return false;
    const uint32_t made = static_cast<uint32_t>(builder.records().size() - initial.size());
    tried.emplace_back(knob, made);
    if (within(made)) return true;
    const float next = next_budget_knob(settings, tried, target);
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
                   target, 100.0 * double(settings.budget_tolerance), attempt + 1, best->second);
      return best->first == knob || build_at(best->first, attempt + 2);
    }
    knob = next;
  }
}

}  // namespace icvk
