// cache_builder.h: the two-pass irradiance-cache build on the GPU (REFERENCE.md a.9, e.3 S3).
//   Pass 1, sparse records, coarse to fine: at each level (a screen grid of halving spacing) the
//   coverage kernel sums every pixel's record weight from the G-buffer; grid pixels below the
//   threshold become sites; their records are computed in one batch (one workgroup each); the
//   radii are neighbour-clamped and the footprints re-binned into tiles. Repeat to the finest level.
//   Pass 2, the splat: every pixel interpolates the records of its tile, with gradients.
// No record is added during the final interpolation, so no seams appear between passes.
// With a record budget (IcSettings::target_records) pass 1 runs until the count is within the
// tolerance, searching the knob (ic_settings.h next_budget_knob); Hessian records are kept raw per
// site across the tries, so a site's rays are traced once and only the radii are re-shaped.
#pragma once
#include <unordered_map>
#include <vector>

#include "ic/cache_build_steps.h"
#include "ic/ic_settings.h"
#include "render/render_passes.h"

namespace icvk {

class CacheBuilder {
 public:
  CacheBuilder(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
               const gpu::FrameUniforms& frame, const RenderBuffers& buffers, const IcSettings& settings,
               const gpu::IcPush& push, vk::TimingTable& timings);

  // Pass 1. `gbuffer` holds the downloaded G-buffer (for choosing sites). Returns false when
  // progress asked to stop (the records made so far stay).
  bool build(const RenderAccumulators& gbuffer, IcStats& stats, std::vector<PassTime>& host_passes,
             const CacheProgress& progress);

  // Pass 2 (with_value) or the coverage alone into result(): xyz E, w the weight sum.
  void splat(bool with_value, const glm::vec3& fallback);

  const std::vector<gpu::IcRecord>& records() const { return records_; }
  // Replaces the records (tests: splat given records) and re-bins them.
  void set_records(const std::vector<gpu::IcRecord>& records);
  const TileBins& bins() const { return bins_; }
  // Records for `sites` (pixel indices) computed on the GPU but not added to the cache (the
  // reference and tests). At most the cache's capacity of sites.
  std::vector<gpu::IcRecord> compute_records(const std::vector<uint32_t>& sites, uint32_t level, uint64_t* rays = nullptr);
  const gpu::IcPush& push() const { return push_; }

  vk::Buffer& result() { return result_; }
  vk::Buffer& direct() { return direct_; }
  vk::Buffer& image() { return image_; }
  std::vector<vk::Binding> bindings() const;
  static const std::vector<VkDescriptorType>& binding_types();

 private:
  bool build_once(const RenderAccumulators& gbuffer, IcStats& stats, std::vector<PassTime>& host_passes,
                  const CacheProgress& progress);
  bool build_to_budget(const RenderAccumulators& gbuffer, IcStats& stats, std::vector<PassTime>& host_passes,
                       const CacheProgress& progress);
  void upload_records();
  // Computes records for `sites` into GPU slots from records_.size() on and returns them; stops
  // early (fewer records) when progress says so.
  std::vector<gpu::IcRecord> sample_records(const std::vector<uint32_t>& sites, uint32_t level, uint64_t& rays,
                                            const CacheProgress& progress, uint32_t level_index, uint32_t levels);
  // The record kernel on `sites` (records as it writes them: Hessian ones raw).
  std::vector<gpu::IcRecord> trace_records(const std::vector<uint32_t>& sites, uint32_t level, uint64_t& rays,
                                           const CacheProgress& progress, uint32_t level_index, uint32_t levels);

  vk::Context& ctx_;
  vk::PipelineLibrary& pipelines_;
  const SceneTables& tables_;
  gpu::FrameUniforms frame_;
  const RenderBuffers& buffers_;
  IcSettings settings_;
  gpu::IcPush push_;
  vk::TimingTable& timings_;
  float scene_size_;
  size_t pixels_;
  uint32_t capacity_;
  std::vector<gpu::IcRecord> records_;
  std::unordered_map<uint32_t, gpu::IcRecord> raw_by_site_;  // Hessian records as the kernel wrote them
  TileBins bins_;
  vk::Buffer sites_, records_gpu_, tile_ranges_, tile_entries_, result_, direct_, image_;
};

}  // namespace icvk
