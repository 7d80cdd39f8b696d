#include "view/sample_slicer.h"

#include <algorithm>
#include <chrono>

#include "shared/pixel_tiles.h"

namespace icvk::view {
namespace {

using Clock = std::chrono::steady_clock;

// Slices are whole 8 x 8 tiles of tiled_pixel; the first guess before any slice was timed is a
// quarter of a 512 x 512 image.
constexpr uint64_t k_tile_invocations = 64;
constexpr uint64_t k_first_slice = 65536;

void add_float(std::vector<glm::vec4>& sums, const std::vector<glm::vec4>& batch) {
  for (size_t i = 0; i < sums.size(); ++i) sums[i] += batch[i];
}

}  // namespace

SampleSlicer::SampleSlicer(vk::Context& ctx, RenderBuffers& buffers, const vk::ComputePipeline& kernel, const char* pass,
                           uint32_t sample_flags, const RenderOptions& options, vk::TimingTable& timings,
                           SliceBudget& budget)
    : ctx_(ctx),
      buffers_(buffers),
      kernel_(kernel),
      pass_(pass),
      flags_(sample_flags),
      spp_(options.spp),
      pixels_(size_t{options.width} * options.height),
      invocations_(gpu::tiled_invocations(options.width, options.height)),
      timings_(timings),
      budget_(budget),
      color_(pixels_, glm::dvec4(0.0)),
      direct_(pixels_, glm::dvec4(0.0)),
      group_color_(pixels_, glm::vec4(0.0f)),
      group_direct_(pixels_, glm::vec4(0.0f)) {
  group_ = samples_per_batch(options, pixels_);
}

bool SampleSlicer::add_sample(const std::function<bool()>& keep_going) {
  if (done()) return true;
  // In a scene with media the one sample kernel is the media path tracer (the others refuse it).
  const std::vector<vk::Binding> bindings = buffers_.sample_bindings();
  for (uint64_t first = 0; first < invocations_;) {
    if (first > 0 && keep_going && !keep_going()) return false;
    const uint64_t n = budget_.next(pass_, invocations_ - first, k_tile_invocations, k_first_slice);
    const Clock::time_point t0 = Clock::now();
    vk::CommandBatch batch(ctx_, "view samples", &timings_);
    if (first == 0) {
      batch.fill_buffer(buffers_.accum_color, 0u);
      batch.fill_buffer(buffers_.accum_direct, 0u);
      if (buffers_.has_media) batch.fill_buffer(buffers_.accum_volume, 0u);
      batch.barrier();
    }
    batch.begin_pass(pass_);
    const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(kernel_, n);
    const gpu::SamplePush push{samples_, 1u, flags_, static_cast<uint32_t>(first)};
    batch.dispatch(kernel_, std::span<const vk::Binding>(bindings), push, grid.x, grid.y);
    batch.end_pass();
    batch.submit_and_wait();
    budget_.timed(pass_, n, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    first += n;
  }
  add_float(group_color_, buffers_.accum_color.download<glm::vec4>(ctx_, pixels_));
  add_float(group_direct_, buffers_.accum_direct.download<glm::vec4>(ctx_, pixels_));
  ++samples_;
  if (++in_group_ == group_ || done()) {
    add_sums(color_, group_color_);
    add_sums(direct_, group_direct_);
    std::fill(group_color_.begin(), group_color_.end(), glm::vec4(0.0f));
    std::fill(group_direct_.begin(), group_direct_.end(), glm::vec4(0.0f));
    in_group_ = 0;
  }
  return true;
}

void SampleSlicer::shown(RenderAccumulators& acc) const {
  acc.color = color_;
  acc.direct = direct_;
  if (in_group_ > 0) {
    add_sums(acc.color, group_color_);
    add_sums(acc.direct, group_direct_);
  }
}

}  // namespace icvk::view
