#include "vk/commands.h"

#include <algorithm>
#include <iostream>
#include <stdexcept>

#include "util/env.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/context.h"
#include "vk/image.h"
#include "vk/pipeline.h"
#include "vk/timing.h"

namespace icvk::vk {
namespace {
constexpr uint32_t k_max_passes_per_batch = 128;

const char* descriptor_type_name(VkDescriptorType t) {
  switch (t) {
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER: return "storage buffer";
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER: return "uniform buffer";
    case VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER: return "uniform texel buffer";
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE: return "storage image";
    default: return "descriptor";
  }
}
}  // namespace

Binding Binding::storage(const Buffer& b, VkDeviceSize offset, VkDeviceSize range) {
  Binding x;
  x.type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  x.buffer = {b.handle(), offset, range};
  x.buffer_range = range == VK_WHOLE_SIZE ? (offset < b.size() ? b.size() - offset : 0) : range;
  x.name = b.name();
  return x;
}

Binding Binding::uniform(const Buffer& b, VkDeviceSize offset, VkDeviceSize range) {
  Binding x = storage(b, offset, range);
  x.type = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  return x;
}

Binding Binding::texel(const TexelBuffer& t) {
  Binding x;
  x.type = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
  x.texel_view = t.view();
  x.name = t.buffer().name();
  return x;
}

Binding Binding::storage_image(const StorageImage& i) {
  Binding x;
  x.type = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  x.image = {VK_NULL_HANDLE, i.view(), VK_IMAGE_LAYOUT_GENERAL};
  x.name = i.name();
  return x;
}

std::chrono::milliseconds default_gpu_timeout() {
  double seconds = std::clamp(env_positive_number("ICVK_GPU_TIMEOUT_S", 300.0), 0.001, 1e6);
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

CommandBatch::CommandBatch(Context& ctx, std::string name, TimingTable* timings)
    : ctx_(ctx), name_(std::move(name)), timings_(timings) {
  if (ctx.device_lost()) throw std::runtime_error("batch '" + name_ + "': the GPU device was lost; no further work can be submitted");
  VkFenceCreateInfo fi{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFence(ctx.device(), &fi, nullptr, &fence));
  fence_ = UniqueFence(ctx.device(), fence);

  timestamps_ = ctx.info().timestamp_valid_bits > 0;
  if (timestamps_) {
    query_capacity_ = 2 * k_max_passes_per_batch;
    VkQueryPoolCreateInfo qi{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qi.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qi.queryCount = query_capacity_;
    VkQueryPool pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateQueryPool(ctx.device(), &qi, nullptr, &pool));
    queries_ = UniqueQueryPool(ctx.device(), pool);
  }

  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.command_pool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd_));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VkResult r = vkBeginCommandBuffer(cmd_, &bi);
  if (r != VK_SUCCESS) vkFreeCommandBuffers(ctx.device(), ctx.command_pool(), 1, &cmd_);
  VK_CHECK(r);
  if (timestamps_) vkCmdResetQueryPool(cmd_, queries_.get(), 0, query_capacity_);
  // Earlier submissions' writes (a staging copy, the previous batch) are visible to this one: a
  // fence orders work for the host only, not device writes before device reads.
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT;
  vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 1, &mb, 0, nullptr, 0,
                       nullptr);
}

CommandBatch::~CommandBatch() {
  if (submitted_ && !finished_) {
    // A batch abandoned after a timeout may still run: give it a grace period. If it is still
    // running then, the GPU is hung and nothing it uses may be freed: report_hang ends the
    // process. (On device loss the wait fails at once, and freeing is allowed.)
    constexpr uint64_t k_grace_ns = 5'000'000'000ull;
    if (vkWaitForFences(ctx_.device(), 1, &fence_.get_ref(), VK_TRUE, k_grace_ns) == VK_TIMEOUT)
      ctx_.report_hang("GPU work in batch '" + name_ + "' (" + stuck_ +
                       ") is still running 5 s after its timeout; the device cannot be recovered safely");
  }
  vkFreeCommandBuffers(ctx_.device(), ctx_.command_pool(), 1, &cmd_);
}

void CommandBatch::begin_pass(std::string_view name) {
  if (open_pass_ >= 0) throw std::logic_error("pass '" + std::string(name) + "' begun inside pass '" + passes_[open_pass_].name + "'");
  if (passes_.size() >= k_max_passes_per_batch)
    throw std::logic_error("batch '" + name_ + "' has more than " + std::to_string(k_max_passes_per_batch) + " passes");
  Pass p{std::string(name), static_cast<uint32_t>(2 * passes_.size()), {}};
  if (ctx_.cmd_begin_label) {
    VkDebugUtilsLabelEXT label{VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT};
    label.pLabelName = p.name.c_str();
    ctx_.cmd_begin_label(cmd_, &label);
  }
  if (timestamps_) vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_.get(), p.query);
  passes_.push_back(std::move(p));
  open_pass_ = static_cast<int>(passes_.size()) - 1;
}

void CommandBatch::end_pass() {
  if (open_pass_ < 0) throw std::logic_error("end_pass without begin_pass in batch '" + name_ + "'");
  Pass& p = passes_[static_cast<size_t>(open_pass_)];
  if (timestamps_) vkCmdWriteTimestamp(cmd_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_.get(), p.query + 1);
  VkEventCreateInfo ei{VK_STRUCTURE_TYPE_EVENT_CREATE_INFO};
  VkEvent event = VK_NULL_HANDLE;
  VK_CHECK(vkCreateEvent(ctx_.device(), &ei, nullptr, &event));
  p.done = UniqueEvent(ctx_.device(), event);
  vkCmdSetEvent(cmd_, event, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT);
  if (ctx_.cmd_end_label) ctx_.cmd_end_label(cmd_);
  open_pass_ = -1;
}

uint32_t CommandBatch::groups_for(const ComputePipeline& pipeline, uint64_t invocations) const {
  uint64_t g = (invocations + pipeline.local_size_x() - 1) / pipeline.local_size_x();
  uint32_t limit = ctx_.info().max_workgroup_count[0];
  if (g > limit)
    throw std::invalid_argument("dispatch of " + std::to_string(invocations) + " invocations of '" + pipeline.name() +
                                "' needs " + std::to_string(g) + " workgroups in x (device limit " + std::to_string(limit) + ")");
  return static_cast<uint32_t>(g);
}

CommandBatch::GroupGrid CommandBatch::groups_2d_for(const ComputePipeline& pipeline, uint64_t invocations) const {
  const uint64_t g = (invocations + pipeline.local_size_x() - 1) / pipeline.local_size_x();
  const uint64_t limit_x = ctx_.info().max_workgroup_count[0], limit_y = ctx_.info().max_workgroup_count[1];
  GroupGrid grid;
  grid.x = static_cast<uint32_t>(std::max<uint64_t>(1, std::min(g, limit_x)));
  const uint64_t y = (g + grid.x - 1) / grid.x;
  if (y > limit_y)
    throw std::invalid_argument("dispatch of " + std::to_string(invocations) + " invocations of '" + pipeline.name() +
                                "' needs " + std::to_string(g) + " workgroups, more than the device's " +
                                std::to_string(limit_x) + " x " + std::to_string(limit_y));
  grid.y = static_cast<uint32_t>(std::max<uint64_t>(1, y));
  return grid;
}

void CommandBatch::dispatch(const ComputePipeline& pipeline, std::span<const Binding> bindings, const void* push,
                            uint32_t push_size, uint32_t gx, uint32_t gy, uint32_t gz) {
  const uint32_t groups[3] = {gx, gy, gz};
  for (int axis = 0; axis < 3; ++axis)
    if (groups[axis] > ctx_.info().max_workgroup_count[axis])
      throw std::invalid_argument("dispatch of '" + pipeline.name() + "': " + std::to_string(groups[axis]) + " workgroups along " +
                                  std::string(1, "xyz"[axis]) + " (device limit " + std::to_string(ctx_.info().max_workgroup_count[axis]) + ")");
  bind(pipeline, bindings, push, push_size);
  vkCmdDispatch(cmd_, gx, gy, gz);
}

void CommandBatch::dispatch_indirect_bound(const Buffer& args, VkDeviceSize offset) {
  if (offset % 4 != 0 || offset + sizeof(VkDispatchIndirectCommand) > args.size())
    throw std::invalid_argument("indirect dispatch: arguments at " + std::to_string(offset) + " do not fit '" + args.name() + "'");
  vkCmdDispatchIndirect(cmd_, args.handle(), offset);
}

void CommandBatch::bind(const ComputePipeline& pipeline, std::span<const Binding> bindings, const void* push,
                        uint32_t push_size) {
  const auto& declared = pipeline.bindings();
  if (bindings.size() != declared.size())
    throw std::invalid_argument("dispatch of '" + pipeline.name() + "': " + std::to_string(bindings.size()) +
                                " bindings given, pipeline declares " + std::to_string(declared.size()));
  if (push_size != pipeline.push_constant_size())
    throw std::invalid_argument("dispatch of '" + pipeline.name() + "': push constants of " + std::to_string(push_size) +
                                " bytes, pipeline declares " + std::to_string(pipeline.push_constant_size()));
  std::vector<VkWriteDescriptorSet> writes;
  writes.reserve(bindings.size());
  uint32_t i = 0;
  for (const Binding& b : bindings) {
    if (b.type != declared[i])
      throw std::invalid_argument("dispatch of '" + pipeline.name() + "': binding " + std::to_string(i) + " ('" +
                                  std::string(b.name) + "') is a " + descriptor_type_name(b.type) + ", pipeline expects a " +
                                  descriptor_type_name(declared[i]));
    if (b.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER || b.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER) {
      const DeviceInfo& info = ctx_.info();
      bool storage = b.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      uint32_t max_range = storage ? info.max_storage_buffer_range : info.max_uniform_buffer_range;
      uint32_t alignment = storage ? info.min_storage_offset_alignment : info.min_uniform_offset_alignment;
      std::string what = "dispatch of '" + pipeline.name() + "': binding " + std::to_string(i) + " ('" + std::string(b.name) + "') ";
      if (b.buffer_range == 0) throw std::invalid_argument(what + "is empty (offset at or past the end of the buffer)");
      if (b.buffer_range > max_range)
        throw std::invalid_argument(what + "spans " + std::to_string(b.buffer_range) + " bytes; the device allows " +
                                    std::to_string(max_range));
      if (alignment > 1 && b.buffer.offset % alignment != 0)
        throw std::invalid_argument(what + "has offset " + std::to_string(b.buffer.offset) + ", not a multiple of " +
                                    std::to_string(alignment));
    }
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = i;
    w.descriptorCount = 1;
    w.descriptorType = b.type;
    w.pBufferInfo = &b.buffer;
    w.pTexelBufferView = &b.texel_view;
    w.pImageInfo = &b.image;
    writes.push_back(w);
    ++i;
  }
  if (!pipeline.dispatched()) {
    pipeline.mark_dispatched();
    if (open_pass_ >= 0) passes_[size_t(open_pass_)].first_dispatches.push_back(&pipeline);
  }
  vkCmdBindPipeline(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.handle());
  if (!writes.empty())
    ctx_.cmd_push_descriptor_set(cmd_, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline.layout(), 0,
                                 static_cast<uint32_t>(writes.size()), writes.data());
  if (push_size) vkCmdPushConstants(cmd_, pipeline.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size, push);
}

void CommandBatch::barrier() {
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_UNIFORM_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT |
                     VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  VkPipelineStageFlags stages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  vkCmdPipelineBarrier(cmd_, stages, stages | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void CommandBatch::copy_buffer(const Buffer& src, const Buffer& dst, VkDeviceSize bytes, VkDeviceSize src_offset,
                               VkDeviceSize dst_offset) {
  VkBufferCopy region{src_offset, dst_offset, bytes};
  vkCmdCopyBuffer(cmd_, src.handle(), dst.handle(), 1, &region);
}

void CommandBatch::fill_buffer(const Buffer& dst, uint32_t value) {
  vkCmdFillBuffer(cmd_, dst.handle(), 0, VK_WHOLE_SIZE, value);
}

namespace {
void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags src_access,
                   VkAccessFlags dst_access, VkPipelineStageFlags src_stages, VkPipelineStageFlags dst_stages) {
  const VkImageMemoryBarrier b = color_image_barrier(image, from, to, src_access, dst_access);
  vkCmdPipelineBarrier(cmd, src_stages, dst_stages, 0, 0, nullptr, 0, nullptr, 1, &b);
}
constexpr VkAccessFlags k_any_access =
    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
constexpr VkPipelineStageFlags k_compute_and_transfer = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
}  // namespace

void CommandBatch::image_to_general(const StorageImage& image) {
  image_barrier(cmd_, image.handle(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, 0, k_any_access,
                VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, k_compute_and_transfer);
}

// Storage images live in GENERAL; the copy goes through TRANSFER_SRC_OPTIMAL and back.
void CommandBatch::copy_image_to_buffer(const StorageImage& image, const Buffer& dst) {
  image_barrier(cmd_, image.handle(), VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT,
                k_compute_and_transfer, VK_PIPELINE_STAGE_TRANSFER_BIT);
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {image.width(), image.height(), 1};
  vkCmdCopyImageToBuffer(cmd_, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.handle(), 1, &region);
  image_barrier(cmd_, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL, VK_ACCESS_TRANSFER_READ_BIT,
                k_any_access, VK_PIPELINE_STAGE_TRANSFER_BIT, k_compute_and_transfer);
}

void CommandBatch::submit_and_wait(std::chrono::milliseconds timeout) { submit_and_wait(timeout, {}, timeout); }

void CommandBatch::submit_and_wait(std::chrono::milliseconds timeout, const std::function<void()>& poll,
                                   std::chrono::milliseconds every) {
  if (submitted_) throw std::logic_error("batch '" + name_ + "' submitted twice");
  if (open_pass_ >= 0) end_pass();
  // Make the results visible to the host once the fence signals.
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0,
                       1, &mb, 0, nullptr, 0, nullptr);
  VK_CHECK(vkEndCommandBuffer(cmd_));

  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  const auto start = std::chrono::steady_clock::now();
  VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &si, fence_.get()));
  submitted_ = true;

  // A pass that dispatches a pipeline for the first time may compile it (lavapipe compiles at the
  // first dispatch): the host then watches the passes' events every millisecond, so that each
  // pass's wall time, less its GPU time, says what its first dispatches cost.
  const bool watch = std::any_of(passes_.begin(), passes_.end(), [](const Pass& p) { return !p.first_dispatches.empty(); });
  const long long limit_ms = std::clamp<long long>(timeout.count(), 0, 1'000'000'000LL);
  long long slice_ms = limit_ms;
  if (poll) slice_ms = std::min<long long>(slice_ms, std::max<long long>(1, every.count()));
  if (watch) slice_ms = std::min<long long>(slice_ms, 1);
  const auto since_start = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  VkResult r = VK_TIMEOUT;
  double last_poll = 0.0;
  for (;;) {
    r = vkWaitForFences(ctx_.device(), 1, &fence_.get_ref(), VK_TRUE, static_cast<uint64_t>(slice_ms) * 1000000ull);
    if (r != VK_TIMEOUT) break;
    const double now = since_start();
    if (now >= double(limit_ms)) break;
    if (watch) watch_passes(now);
    if (poll && now - last_poll >= double(every.count())) {
      last_poll = now;
      poll();
    }
  }
  if (r == VK_TIMEOUT) {
    stuck_ = stuck_pass_description();
    throw GpuTimeoutError("GPU work in batch '" + name_ + "' did not finish within " + std::to_string(limit_ms / 1000.0) + " s (" +
                          stuck_ + "). The kernel may be stuck in a loop, or the work is too large for this device; "
                          "ICVK_GPU_TIMEOUT_S raises the limit.");
  }
  if (r == VK_ERROR_DEVICE_LOST) {
    finished_ = true;  // nothing runs on a lost device: its objects may be freed
    ctx_.mark_device_lost();
  }
  VK_CHECK(r);
  finished_ = true;
  if (watch) watch_passes(since_start());
  collect_timings();
}

void CommandBatch::watch_passes(double since_submit_ms) {
  for (Pass& p : passes_)
    if (p.seen_done_ms < 0.0 && vkGetEventStatus(ctx_.device(), p.done.get()) == VK_EVENT_SET) p.seen_done_ms = since_submit_ms;
}

// Each pass with first dispatches: its wall time as the host saw its events (from the previous
// pass's end), shared by the pipelines it dispatched first. That is the pass's work plus whatever
// the first dispatch cost: lavapipe 22.3 compiles inside the pass (its timestamps include it),
// other drivers at pipeline creation. (The GPU time is not subtracted for that reason: on
// lavapipe it would take the compile away.)
void CommandBatch::attribute_compile_times(const std::vector<double>& gpu_ms) {
  double previous = 0.0;
  for (size_t i = 0; i < passes_.size(); ++i) {
    const Pass& p = passes_[i];
    double end = p.seen_done_ms >= 0.0 ? p.seen_done_ms : previous;
    // A pass seen done in the same poll as the one before it: its GPU time is the better figure.
    if (end <= previous && i < gpu_ms.size()) end = previous + gpu_ms[i];
    if (!p.first_dispatches.empty())
      for (const ComputePipeline* pipeline : p.first_dispatches)
        pipeline->set_first_dispatch_ms((end - previous) / double(p.first_dispatches.size()));
    previous = std::max(previous, end);
  }
}

// Which pass the GPU was in when the wait gave up. Events, not timestamp queries: lavapipe's
// vkGetQueryPoolResults waits for the device to go idle, which never happens on a hung kernel,
// while vkGetEventStatus only reads a flag on every driver.
std::string CommandBatch::stuck_pass_description() {
  if (passes_.empty()) return "no named passes";
  for (const Pass& p : passes_) {
    if (vkGetEventStatus(ctx_.device(), p.done.get()) != VK_EVENT_SET) return "stuck in pass '" + p.name + "'";
  }
  return "all passes finished; stuck after the last one";
}

void CommandBatch::collect_timings() {
  std::vector<double> gpu_ms;
  if (timestamps_ && !passes_.empty()) {
    std::vector<uint64_t> ticks(2 * passes_.size());
    VK_CHECK(vkGetQueryPoolResults(ctx_.device(), queries_.get(), 0, static_cast<uint32_t>(ticks.size()),
                                   ticks.size() * sizeof(uint64_t), ticks.data(), sizeof(uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    uint32_t bits = ctx_.info().timestamp_valid_bits;
    uint64_t mask = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
    const double ms_per_tick = static_cast<double>(ctx_.info().timestamp_period_ns) * 1e-6;
    double idle = 0.0;
    for (size_t i = 0; i < passes_.size(); ++i) {
      const Pass& p = passes_[i];
      uint64_t t0 = ticks[p.query] & mask, t1 = ticks[p.query + 1] & mask;
      uint64_t dt = (t1 - t0) & mask;  // wraps correctly within the valid bits
      gpu_ms.push_back(static_cast<double>(dt) * ms_per_tick);
      if (timings_) timings_->add(p.name, gpu_ms.back());
      // The gap from the previous pass's end to this one's start: barriers, and what the GPU waits for.
      if (i > 0) idle += static_cast<double>((t0 - (ticks[passes_[i - 1].query + 1] & mask)) & mask) * ms_per_tick;
    }
    if (timings_) timings_->add_idle(idle);
  }
  attribute_compile_times(gpu_ms);
}

}  // namespace icvk::vk
