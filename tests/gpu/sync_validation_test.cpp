// Synchronization validation really is on: a read-after-write between two dispatches without a
// barrier must be reported, and the same pair with batch.barrier() between them must not.
#include <gtest/gtest.h>

#include "support/gpu_env.h"
#include "support/unit_dispatch.h"
#include "vk/buffer.h"
#include "vk/commands.h"

namespace icvk::test {
namespace {
using namespace icvk::gpu;

using SyncValidation = GpuTest;

void write_then_read(vk::Context& ctx, vk::PipelineLibrary& lib, bool with_barrier) {
  vk::PipelineDesc d;
  d.shader = &test_shader("tests/spin");
  d.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  d.push_constant_size = sizeof(UnitDispatchParams);
  const vk::ComputePipeline& writer = lib.get(d);
  d.shader = &test_shader("tests/rng_probe");
  const vk::ComputePipeline& reader = lib.get(d);
  vk::Buffer in(ctx, 64 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "in");
  vk::Buffer mid(ctx, 64 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "mid");
  vk::Buffer out(ctx, 128 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "out");
  UnitDispatchParams p{};
  p.count = 64;
  p.param0 = 1;
  vk::CommandBatch batch(ctx, "write then read");
  batch.dispatch(writer, {vk::Binding::storage(in), vk::Binding::storage(mid)}, p, 1);
  if (with_barrier) batch.barrier();
  batch.dispatch(reader, {vk::Binding::storage(mid), vk::Binding::storage(out)}, p, 1);
  batch.submit_and_wait();
}

TEST_F(SyncValidation, MissingBarrierIsReported) {
  write_then_read(ctx(), pipelines(), false);
  EXPECT_GE(acknowledge_validation_messages(), 1u) << "a read-after-write hazard went unreported";
}

TEST_F(SyncValidation, BarrierSilencesIt) { write_then_read(ctx(), pipelines(), true); }

}  // namespace
}  // namespace icvk::test
