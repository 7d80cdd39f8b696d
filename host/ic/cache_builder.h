// cache_builder.h: the two-pass cache build on the GPU (REFERENCE.md a.9, e.3 S3), generic over
// the kind of record (record_kind.h).
//   Pass 1, sparse records, coarse to fine. Each level is one submission that stays on the GPU:
//     coverage (every pixel's weight sum from the records so far)
//     -> select sites (grid points below the threshold, a deterministic stream compaction)
//     -> sample records (one workgroup per site, dispatched from the GPU's own count)
//     -> shape (Hessian radii from the raw records)
//     -> bin (footprints into screen tiles, sorted per tile)
//   and the host reads back the level's counts, never an image. Neighbour clamping, when asked
//   for, runs on the host between levels (an exact grid search; see docs/irradiance-cache.md).
//   Pass 2, the splat: every pixel interpolates the records of its tile, with gradients.
// No record is added during the final interpolation, so no seams appear between passes.
// build_to_budget (below) searches the knob for a record count: Hessian records are kept raw per
// site on the GPU across its tries (a per-pixel memo), so a site's rays are traced once and only
// the radii are re-shaped.
// The preview (host/view/) gives the builder a slice budget: each level's coverage, record and
// splat dispatches are then cut into submissions of about the budget (the same records, the same
// bits: a record or pixel depends only on its own index), and a level hook shows each level.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "ic/cache_build_steps.h"
#include "ic/ic_settings.h"
#include "ic/radiance_tables.h"
#include "ic/record_kind.h"
#include "render/render_passes.h"
#include "util/slice_budget.h"

namespace icvk {

class CacheBuilder {
 public:
  CacheBuilder(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
               const gpu::FrameUniforms& frame, const RenderBuffers& buffers, const IcSettings& settings,
               const gpu::IcPush& push, vk::TimingTable& timings, const RecordKind& kind = irradiance_records(),
               const RadianceTables* radiance = nullptr);

  // Pass 1 (with a record budget, build_to_budget). Returns false when progress asked to stop
  // (the records made so far stay).
  bool build(IcStats& stats, std::vector<PassTime>& host_passes, const CacheProgress& progress);
  // One coarse-to-fine build at the current knob, adding to the records there are.
  bool build_levels(IcStats& stats, std::vector<PassTime>& host_passes, const CacheProgress& progress);

  // Pass 2 (with_value) or the coverage alone into result(): xyz E, w the weight sum; with_value
  // and a view-dependent kind (radiance records) also the light each pixel reflects into
  // rc_result() (rc_splat.comp). With a slice budget, in slices, asking keep_going between them;
  // false when it said stop.
  bool splat(bool with_value, const glm::vec3& fallback, const std::function<bool()>& keep_going = {});

  // Cuts the build's and the splat's dispatches to `budget` (null: one submission a level, the
  // headless render). The budget learns the costs, so it outlives the builder.
  void set_slice_budget(SliceBudget* budget) { budget_ = budget; }
  // Called after each finished level (records() holds the cache so far, binned on the GPU);
  // returning false stops the build as a false progress does.
  using LevelHook = std::function<bool(uint32_t levels_done, uint32_t levels)>;
  void set_level_hook(LevelHook hook) { level_hook_ = std::move(hook); }

  const std::vector<gpu::IcRecord>& records() const { return records_; }
  // Replaces the records (tests: splat given records; the budget search's tries) and bins them.
  void set_records(const std::vector<gpu::IcRecord>& records);
  // Replaces the records with `records` and their coefficients (a cache file's, an earlier view's):
  // radiance records must be of this cache's order, irradiance records only serve an irradiance
  // cache (std::invalid_argument, naming both).
  void set_records(const CacheRecords& records);
  // The records and, for radiance records, their coefficients.
  CacheRecords cache_records() const;
  // The tile lists the GPU made (downloaded: for tests and the CPU reference).
  TileBins bins() const;
  // Records for `sites` (pixel indices) computed on the GPU but not added to the cache (the
  // reference and tests). At most the cache's capacity of sites.
  std::vector<gpu::IcRecord> compute_records(const std::vector<uint32_t>& sites, uint32_t level, uint64_t* rays = nullptr);
  // Radiance records: the coefficients of records [first, first + count) (order^2 each,
  // gpu::k_rc_coefficient_floats floats per coefficient), as the record kernel wrote them; and
  // the records' order (0 for irradiance records).
  std::vector<float> coefficients(uint32_t first, uint32_t count) const;
  uint32_t rc_order() const { return rc_order_; }
  size_t coefficient_bytes_per_record() const { return coefficient_floats_ * sizeof(float); }
  const RecordKind& kind() const { return kind_; }
  const gpu::IcPush& push() const { return push_; }
  const IcSettings& settings() const { return settings_; }
  // The budget search's knob: eps for the Hessian metric, a otherwise (ic_settings.h).
  void set_knob(float knob);

  vk::Buffer& result() { return result_; }
  vk::Buffer& direct() { return direct_; }
  vk::Buffer& image() { return image_; }
  vk::Buffer& rc_result() { return rc_result_; }
  std::vector<vk::Binding> bindings() const;
  // The kernels' bindings: the irradiance cache's, and with radiance records theirs too.
  const std::vector<VkDescriptorType>& binding_types() const;
  // The pipeline of one of the kind's kernels, specialized with the scene's features, the cache
  // switches in `switches` and `extra` constants.
  const vk::ComputePipeline& kernel(const char* shader, uint32_t switches, const std::vector<vk::SpecConstant>& extra = {},
                                    uint32_t push_size = sizeof(gpu::IcPush),
                                    uint32_t local_size = ICVK_DEFAULT_LOCAL_SIZE_X) const;

 private:
  // One level's grid of candidate sites.
  struct Level {
    uint32_t index = 0, spacing = 0, offset = 0, grid_x = 0, grid_y = 0;
    uint32_t points() const { return grid_x * grid_y; }
  };
  // The steps of a level, each recording into the caller's batch.
  // first, count: a slice of the dispatch (coverage: tiled invocations; sample: the level's
  // records); count 0 is all of it (the sample pass then dispatches from the GPU's own count).
  void record_coverage(vk::CommandBatch& batch, uint64_t first = 0, uint64_t count = 0);
  void record_select_sites(vk::CommandBatch& batch, const Level& level);
  void record_sample(vk::CommandBatch& batch, const Level& level, uint32_t first = 0, uint32_t count = 0);
  void record_shape(vk::CommandBatch& batch, const Level& level);
  void record_bin(vk::CommandBatch& batch, uint32_t max_records);
  gpu::IcStepPush step_push(const Level& level) const;
  // One level in submissions of the slice budget; false when `keep_going` stopped it. `selected` says
  // whether the level's select ran (the counters then describe its sites).
  bool run_level_sliced(const Level& level, const std::function<bool()>& keep_going, bool& selected);
  // A timed submission of `units` of `work` for the slice budget.
  void submit_slice(vk::CommandBatch& batch, const char* work, uint64_t units);
  // ICVK_SPEC_IC_MEMO: 1 when raw records go to the budget search's memo store.
  uint32_t memo() const { return raw_capacity_ > 0 ? 1u : 0u; }
  uint32_t refine() const { return gpu::ic_refines(push_.record_error, push_.record_budget) ? 1u : 0u; }

  // Bins the records on the GPU (its own submission), growing the tile lists until they fit.
  void bin_all();
  gpu::IcCounters counters() const;
  void write_counters(const gpu::IcCounters& c);
  // After a level cut short by a cancel: keeps the records that were finished.
  void keep_finished_records(const gpu::IcCounters& c);
  std::vector<gpu::IcRecord> download_records(uint32_t count) const;

  vk::Context& ctx_;
  vk::PipelineLibrary& pipelines_;
  const SceneTables& tables_;
  const RecordKind& kind_;
  const RadianceTables* radiance_;
  uint32_t rc_order_;
  size_t coefficient_floats_;  // per record
  gpu::FrameUniforms frame_;
  const RenderBuffers& buffers_;
  IcSettings settings_;
  gpu::IcPush push_;
  vk::TimingTable& timings_;
  float scene_size_;
  size_t pixels_;
  uint32_t capacity_;
  uint32_t raw_capacity_ = 0;  // the budget search's memo store (0: no memo)
  uint32_t tiles_x_, tiles_y_;
  std::vector<gpu::IcRecord> records_;
  SliceBudget* budget_ = nullptr;
  LevelHook level_hook_;
  vk::Buffer sites_, records_gpu_, tile_ranges_, tile_entries_, result_, direct_, image_;
  vk::Buffer counters_, taken_, memo_, select_, groups_, raw_, tile_rects_, tile_cursor_;
  vk::Buffer coefficients_, rc_result_;  // radiance records only
};

// The record-budget search (IcSettings::target_records): builds until the record count is within
// the tolerance of the target, searching the knob (ic_settings.h next_budget_knob).
bool build_to_budget(CacheBuilder& builder, IcStats& stats, std::vector<PassTime>& host_passes,
                     const CacheProgress& progress);

}  // namespace icvk
