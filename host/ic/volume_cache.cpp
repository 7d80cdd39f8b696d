#include "ic/volume_cache.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>

#include "render/cpu_shading.h"
#include "render/volume_records.h"
#include "shared/layout.h"
#include "shared/volume_cache.h"
#include "util/fault.h"

namespace icvk {
namespace {

using Clock = std::chrono::steady_clock;

// The media kernels' bindings and the cache's six (shared/layout.h ICVK_BINDING_VC_*).
// (A function's static: k_media_render_bindings lives in another file, initialized in its own time.)
const std::vector<VkDescriptorType>& vc_bindings() {
  static const std::vector<VkDescriptorType> b = [] {
    std::vector<VkDescriptorType> v = k_media_render_bindings;
    for (int i = 0; i < 6; ++i) v.push_back(VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
    return v;
  }();
  return b;
}

constexpr uint32_t k_chunk_samples = 32;    // samples per gather invocation
constexpr float k_coverage_threshold = 0.5f;  // a site with a smaller weight sum gets a record
constexpr uint32_t k_subpixels = 2;         // march rays per pixel: 2 x 2
constexpr size_t k_gather_batch = 4096;     // sites per gather dispatch
constexpr uint32_t k_single_samples = 64;   // light samples per march ray for direct single scattering

vk::Buffer storage(vk::Context& ctx, size_t bytes, const char* name) {
  return vk::Buffer(ctx, std::max<size_t>(bytes, 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
                    name);
}

// The size S of the media the camera sees: the diagonal of their boxes (of the scene's bounding
// sphere for a medium everywhere). Record radii are fractions of it.
float media_size(const SceneTables& tables) {
  float size = 0.0f;
  for (const gpu::GpuMedium& m : tables.media) {
    if (m.bounds == gpu::k_medium_everywhere) size = std::max(size, 2.0f * tables.scene_radius);
    else size = std::max(size, glm::length(m.box_max - m.box_min));
  }
  return std::min(size, 2.0f * tables.scene_radius);
}

class VolumeCacheBuild {
 public:
  VolumeCacheBuild(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                   const gpu::FrameUniforms& frame, RenderBuffers& buffers, const RenderOptions& options,
                   vk::TimingTable& timings)
      : ctx_(ctx), tables_(tables), frame_(frame), buffers_(buffers), options_(options), timings_(timings),
        gather_(render_pipeline(pipelines, "passes/vc_gather", tables.feature_mask, vc_bindings(), sizeof(gpu::VcPush))),
        march_(render_pipeline(pipelines, "passes/vc_march", tables.feature_mask, vc_bindings(), sizeof(gpu::VcPush))) {
    size_ = media_size(tables);
    r_max_ = size_ / 8.0f;
    r_min_ = size_ / 64.0f;
    const uint32_t rays = std::max(options.ic.rays, 2u);
    push_.nz = std::max(1u, static_cast<uint32_t>(std::lround(std::sqrt(rays / 2.0))));
    push_.nphi = 2 * push_.nz;
    push_.chunk_samples = std::min(k_chunk_samples, push_.nz * push_.nphi);
    push_.chunks = (push_.nz * push_.nphi + push_.chunk_samples - 1) / push_.chunk_samples;
    push_.fd_step = 1e-4f * size_;
    push_.march_step = r_min_;
    push_.subpixels = k_subpixels;
    push_.single_samples = k_single_samples;
    push_.flags = options.ic.volume_direct_single ? 0u : gpu::k_vc_single_in_records;
  }

  uint32_t samples() const { return push_.nz * push_.nphi; }
  const std::vector<VolumeRecord>& records() const { return records_; }

  // Pass 1: levels of sites along the camera rays, coarse to fine; false when stopped.
  bool build(const RenderAccumulators& acc, RenderResult& r, const CacheProgress& progress) {
    const uint32_t levels = static_cast<uint32_t>(std::lround(std::log2(r_max_ / r_min_))) + 1;
    for (uint32_t level = 0; level < levels; ++level) {
      if (progress && !progress(level, levels, static_cast<uint32_t>(records_.size()), r.ic.gather_rays)) return false;
      const float spacing = r_max_ / float(1u << level);
      const std::vector<std::pair<glm::vec3, uint32_t>> sites = select_sites(acc, spacing);
      IcLevelStats stats;
      stats.spacing = static_cast<uint32_t>(std::lround(spacing / size_ * 1000.0f));  // per mille of S
      stats.records = static_cast<uint32_t>(sites.size());
      r.ic.levels.push_back(stats);
      gather(sites, r);
      if (records_.size() >= options_.ic.max_records) {
        r.ic.record_limit_reached = true;
        break;
      }
    }
    return true;
  }

  // Pass 2: every pixel's light scattered in the media, from the records.
  std::vector<glm::vec4> march(RenderResult& r) {
    const std::vector<float> packed = pack_volume_records(records_);
    const VolumeLookupGrid grid = build_volume_lookup_grid(records_);
    vk::Buffer records = storage(ctx_, packed.size() * sizeof(float), "vc records");
    vk::Buffer cells = storage(ctx_, grid.first.size() * sizeof(uint32_t), "vc cells");
    vk::Buffer entries = storage(ctx_, grid.entries.size() * sizeof(uint32_t), "vc entries");
    if (!packed.empty()) records.upload(ctx_, std::span<const float>(packed));
    cells.upload(ctx_, std::span<const uint32_t>(grid.first));
    if (!grid.entries.empty()) entries.upload(ctx_, std::span<const uint32_t>(grid.entries));
    const size_t pixels = size_t{options_.width} * options_.height;
    vk::Buffer volume = image_buffer(ctx_, pixels, "vc volume");
    gpu::VcPush p = push_;
    p.grid_origin = grid.origin;
    p.cell_size = grid.cell;
    p.grid_dims = grid.dims;
    p.fallback = fallback();
    vk::Buffer unused = storage(ctx_, 16, "vc unused");
    vk::Buffer rays = storage(ctx_, pixels * sizeof(uint32_t), "vc march rays");
    const std::vector<vk::Binding> b = bindings(unused, rays, records, cells, entries, volume);
    run_pass("vc march", march_, b, p, gpu::tiled_invocations(options_.width, options_.height));
    r.ic.volume_records = static_cast<uint32_t>(records_.size());
    r.ic.volume_samples = samples();
    r.ic.volume_record_bytes = packed.size() * sizeof(float);
    r.ic.volume_lookup_bytes = (grid.first.size() + grid.entries.size()) * sizeof(uint32_t);
    for (uint32_t n : rays.download<uint32_t>(ctx_, pixels)) r.rays += n;
    return volume.download<glm::vec4>(ctx_, pixels);
  }

 private:
  // One timed pass of one dispatch, waited for.
  void run_pass(const char* name, const vk::ComputePipeline& pipeline, const std::vector<vk::Binding>& b,
                const gpu::VcPush& p, uint64_t invocations) {
    vk::CommandBatch batch(ctx_, name, &timings_);
    batch.begin_pass(name);
    const vk::CommandBatch::GroupGrid groups = batch.groups_2d_for(pipeline, invocations);
    batch.dispatch(pipeline, std::span<const vk::Binding>(b), p, groups.x, groups.y);
    batch.end_pass();
    batch.submit_and_wait();
  }

  std::vector<vk::Binding> bindings(const vk::Buffer& sites, const vk::Buffer& sums, const vk::Buffer& records,
                                    const vk::Buffer& cells, const vk::Buffer& entries, const vk::Buffer& volume) const {
    std::vector<vk::Binding> b = buffers_.sample_bindings();
    for (const vk::Buffer* x : {&sites, &sums, &records, &cells, &entries, &volume}) b.push_back(vk::Binding::storage(*x));
    return b;
  }

  // The records' mean incident radiance (band 0): what a march step no record reaches takes.
  glm::vec3 fallback() const {
    glm::dvec3 sum(0.0);
    for (const VolumeRecord& rec : records_) sum += glm::dvec3(rec.c[0] * gpu::k_vc_y0);
    return records_.empty() ? glm::vec3(0.0f) : glm::vec3(sum / double(records_.size()));
  }

  // The level's new sites: points at spacing / 2 along the camera rays of every stride-th pixel,
  // within each medium, whose weight sum (records so far, and this level's new ones at radius
  // `spacing`) is below k_coverage_threshold.
  std::vector<std::pair<glm::vec3, uint32_t>> select_sites(const RenderAccumulators& acc, float spacing) {
    VolumeCoverage coverage(r_max_);
    for (const VolumeRecord& rec : records_) coverage.add(rec.position, rec.radius, rec.medium);
    // Pixel stride: neighbouring rays about spacing / 2 apart where the media begin.
    double entry_sum = 0.0;
    uint32_t entry_count = 0;
    const uint32_t w = options_.width, h = options_.height;
    for (uint32_t y = 0; y < h; y += 8)
      for (uint32_t x = 0; x < w; x += 8) {
        const glm::vec3 d = gpu::camera_direction(frame_, x + 0.5f, y + 0.5f);
        for (const gpu::GpuMedium& m : tables_.media) {
          const glm::vec2 span = gpu::medium_interval(m, frame_.cam_position, d, acc.position_depth[y * w + x].w);
          if (span.y > span.x) entry_sum += double(span.x + 0.5f * (span.y - span.x)), ++entry_count;
        }
      }
    const double distance = entry_count ? entry_sum / entry_count : 1.0;
    const uint32_t stride = static_cast<uint32_t>(
        std::clamp(0.5 * double(spacing) / std::max(double(frame_.cam_pixel_spread) * distance, 1e-9), 1.0, double(std::max(w, h))));
    std::vector<std::pair<glm::vec3, uint32_t>> sites;
    for (uint32_t y = stride / 2; y < h; y += stride)
      for (uint32_t x = stride / 2; x < w; x += stride) {
        const glm::vec3 d = gpu::camera_direction(frame_, x + 0.5f, y + 0.5f);
        for (uint32_t i = 0; i < tables_.media.size(); ++i) {
          const gpu::GpuMedium& m = tables_.media[i];
          glm::vec2 span = gpu::medium_interval(m, frame_.cam_position, d, acc.position_depth[y * w + x].w);
          span.y = std::min(span.y, span.x + 4.0f * size_);
          for (float t = span.x + 0.25f * spacing; t < span.y; t += 0.5f * spacing) {
            const glm::vec3 p = frame_.cam_position + t * d;
            if (coverage.weight(p, i) >= k_coverage_threshold) continue;
            if (records_.size() + sites.size() >= options_.ic.max_records) return sites;
            sites.push_back({p, i});
            coverage.add(p, spacing, i);
          }
        }
      }
    return sites;
  }

  // Gathers the sites' records (vc_gather.comp) and finishes them with their radii, in batches of
  // k_gather_batch sites (their sums: 1 KiB per invocation).
  void gather(const std::vector<std::pair<glm::vec3, uint32_t>>& sites, RenderResult& r) {
    for (size_t first = 0; first < sites.size(); first += k_gather_batch)
      gather_batch(std::span(sites).subspan(first, std::min(k_gather_batch, sites.size() - first)), r);
  }

  void gather_batch(std::span<const std::pair<glm::vec3, uint32_t>> sites, RenderResult& r) {
    std::vector<glm::vec4> site_data;
    for (const auto& [p, m] : sites) site_data.push_back(glm::vec4(p, std::bit_cast<float>(m)));
    const size_t invocations = sites.size() * push_.chunks;
    vk::Buffer site_buffer = storage(ctx_, site_data.size() * sizeof(glm::vec4), "vc sites");
    vk::Buffer sums = storage(ctx_, invocations * gpu::k_vc_sum_floats * sizeof(float), "vc sums");
    site_buffer.upload(ctx_, std::span<const glm::vec4>(site_data));
    vk::Buffer unused = storage(ctx_, 16, "vc unused");
    gpu::VcPush p = push_;
    p.site_count = static_cast<uint32_t>(sites.size());
    p.stream_base = 0x40000000u + static_cast<uint32_t>(records_.size());  // one stream per record
    const std::vector<vk::Binding> b = bindings(site_buffer, sums, unused, unused, unused, unused);
    run_pass("vc gather", gather_, b, p, invocations);
    const std::vector<float> out = sums.download<float>(ctx_, invocations * gpu::k_vc_sum_floats);
    std::vector<float> total(gpu::k_vc_sum_floats);
    for (size_t s = 0; s < sites.size(); ++s) {
      std::fill(total.begin(), total.end(), 0.0f);
      for (uint32_t c = 0; c < push_.chunks; ++c) {
        const float* part = out.data() + (s * push_.chunks + c) * gpu::k_vc_sum_floats;
        for (uint32_t k = 0; k < gpu::k_vc_sum_floats; ++k) total[k] += part[k];
      }
      VolumeRecord rec = finish_volume_record(sites[s].first, sites[s].second, total.data(), samples());
      // At least a pixel at the record's distance: the march's rays spread over the pixel, and
      // the sites sit on its centre ray (at 16 x 16 the fog box's pixels are three times r_min;
      // without this the cache was 5 % low there).
      const float footprint = frame_.cam_pixel_spread * glm::length(rec.position - frame_.cam_position);
      const float floor = std::min(std::max(r_min_, footprint), r_max_);
      set_volume_record_radius(rec, options_.ic.accuracy, floor, r_max_);
      r.ic.gather_rays += static_cast<uint64_t>(rec.rays);
      records_.push_back(rec);
    }
  }

  vk::Context& ctx_;
  const SceneTables& tables_;
  gpu::FrameUniforms frame_;
  RenderBuffers& buffers_;
  const RenderOptions& options_;
  vk::TimingTable& timings_;
  const vk::ComputePipeline& gather_;
  const vk::ComputePipeline& march_;
  gpu::VcPush push_{};
  float size_ = 1.0f, r_min_ = 0.0f, r_max_ = 0.0f;
  std::vector<VolumeRecord> records_;
};

}  // namespace

void render_volume_ic(vk::Context& ctx, vk::PipelineLibrary& pipelines, const SceneTables& tables,
                      const gpu::FrameUniforms& frame, RenderBuffers& buffers, const RenderOptions& options,
                      uint64_t invocations, vk::TimingTable& timings, RenderAccumulators& acc, RenderResult& r,
                      const RenderProgress& progress, const CacheProgress& cache_progress) {
  const size_t pixels = size_t{options.width} * options.height;
  download_gbuffer(ctx, buffers, pixels, acc);
  // The light from surfaces: the path tracer, its camera rays' first flights only attenuating.
  fault_phase("pathtrace");
  const vk::ComputePipeline& pt = render_pipeline(pipelines, "passes/pathtrace_media", tables.feature_mask,
                                                  k_media_render_bindings);
  const uint32_t samples = accumulate_samples(ctx, pt, "pathtrace", buffers, buffers.sample_bindings(), options,
                                              invocations, timings, acc, r, progress, gpu::k_sample_transmit_first);
  add_pass_time(r.passes, timings, "pathtrace", samples);
  finish_images(acc, options.width, options.height, samples, r);
  r.samples_done = samples;
  if (r.interrupted) return;

  const auto cache_start = Clock::now();
  fault_phase("volume records");
  VolumeCacheBuild cache(ctx, pipelines, tables, frame, buffers, options, timings);
  if (!cache.build(acc, r, cache_progress)) r.interrupted = true;
  fault_phase("volume march");
  const std::vector<glm::vec4> volume = cache.march(r);
  r.volume.assign(3 * pixels, 0.0f);
  double missed = 0.0;
  for (size_t i = 0; i < pixels; ++i) {
    for (int c = 0; c < 3; ++c) {
      r.volume[3 * i + c] = volume[i][c];
      r.color[3 * i + c] += volume[i][c];
      r.indirect[3 * i + c] = r.color[3 * i + c] - r.direct[3 * i + c];
    }
    missed += double(volume[i].w);
  }
  r.ic.records = static_cast<uint32_t>(cache.records().size());
  r.ic.volume_missed = static_cast<float>(missed / double(std::max<size_t>(pixels, 1)));
  r.rays += r.ic.gather_rays;
  for (const char* pass : {"vc gather", "vc march"}) {
    const vk::PassTiming* t = timings.find(pass);
    add_pass_time(r.passes, timings, pass, t ? t->count : 0);
    if (t) r.ic_gpu_ms += t->total_ms;
  }
  r.ic_wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - cache_start).count();
}

}  // namespace icvk
