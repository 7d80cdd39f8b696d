// Submission: GPU timestamps per named pass, a fence timeout that names the stuck pass instead of
// blocking forever, and what lavapipe does to long loops.
#include <gtest/gtest.h>

#include <atomic>
#include <algorithm>
#include <chrono>
#include <thread>
#include <vector>

#include "shared/rng.h"
#include "support/gpu_env.h"
#include "support/unit_dispatch.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/timing.h"

namespace icvk::test {
namespace {
using namespace icvk::gpu;

const vk::ComputePipeline& spin_pipeline(vk::PipelineLibrary& lib) {
  vk::PipelineDesc desc;
  desc.shader = &test_shader("tests/spin");
  desc.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  desc.push_constant_size = sizeof(UnitDispatchParams);
  return lib.get(desc);
}

UnitDispatchParams hash_rounds(uint32_t threads, uint32_t rounds) {
  UnitDispatchParams p{};
  p.count = threads;
  p.param0 = rounds;
  p.param1 = 0;
  return p;
}

using Submit = GpuTest;

TEST_F(Submit, TimestampsLandInTheTimingTablePerPass) {
  const vk::ComputePipeline& spin = spin_pipeline(pipelines());
  vk::Buffer flag(ctx(), 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "flag");
  vk::Buffer out(ctx(), 4096 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "out");
  {  // untimed warm-up: lavapipe compiles the kernel at its first dispatch
    vk::CommandBatch warm(ctx(), "warm-up");
    warm.dispatch(spin, {vk::Binding::storage(flag), vk::Binding::storage(out)}, hash_rounds(64, 1), 1);
    warm.submit_and_wait();
  }
  vk::TimingTable timings;
  for (int run = 0; run < 2; ++run) {
    vk::CommandBatch batch(ctx(), "timed", &timings);
    batch.begin_pass("short");
    batch.dispatch(spin, {vk::Binding::storage(flag), vk::Binding::storage(out)}, hash_rounds(4096, 200),
                   batch.groups_for(spin, 4096));
    batch.end_pass();
    batch.barrier();
    batch.begin_pass("long");
    batch.dispatch(spin, {vk::Binding::storage(flag), vk::Binding::storage(out)}, hash_rounds(4096, 8000),
                   batch.groups_for(spin, 4096));
    batch.end_pass();
    batch.submit_and_wait();
  }
  ASSERT_EQ(timings.rows().size(), 2u);
  const vk::PassTiming* s = timings.find("short");
  const vk::PassTiming* l = timings.find("long");
  ASSERT_TRUE(s && l);
  EXPECT_EQ(s->count, 2u);
  EXPECT_EQ(l->count, 2u);
  EXPECT_GT(s->total_ms, 0.0);
  EXPECT_GT(l->total_ms, s->total_ms) << "40x the work should take longer:\n" << timings.format();
  std::cerr << timings.format();
}

// A kernel that waits for a flag only the host sets: submit_and_wait must give up at its timeout
// with an error naming the batch and the pass; once the host lets the kernel finish, the batch
// tears down normally and the context stays usable.
TEST_F(Submit, TimeoutNamesTheStuckPass) {
  const vk::ComputePipeline& spin = spin_pipeline(pipelines());
  vk::Buffer flag(ctx(), 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload, "flag");
  // Thousands of workgroups, each polling up to `polls` times: seconds of work without the flag.
  // lavapipe ends an invocation's loops at 65535 iterations; other drivers can poll far longer.
  const uint32_t groups = 16384;
  const uint32_t polls = ctx().info().driver_name == "llvmpipe" ? 60000u : (1u << 24);
  vk::Buffer out(ctx(), groups * 64 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Readback, "out");
  auto* words = static_cast<volatile uint32_t*>(flag.mapped_data());
  words[0] = 1;  // warm-up: compile the kernel (lavapipe compiles at the first dispatch), no waiting
  {
    vk::CommandBatch warm(ctx(), "warm-up");
    UnitDispatchParams p{};
    p.count = 1;
    p.param0 = polls;
    p.param1 = 1;
    warm.dispatch(spin, {vk::Binding::storage(flag), vk::Binding::storage(out)}, p, 1);
    warm.submit_and_wait();
  }
  words[0] = 0;
  words[1] = 0;
  UnitDispatchParams p{};
  p.count = groups * 64;
  p.param0 = polls;
  p.param1 = 1;  // wait for the flag
  {
    vk::CommandBatch batch(ctx(), "spin batch");
    batch.begin_pass("wait for host");
    batch.dispatch(spin, {vk::Binding::storage(flag), vk::Binding::storage(out)}, p, groups);
    batch.end_pass();
    auto t0 = std::chrono::steady_clock::now();
    bool timed_out = false;
    try {
      batch.submit_and_wait(std::chrono::milliseconds(50));
    } catch (const vk::GpuTimeoutError& e) {
      timed_out = true;
      std::string m = e.what();
      EXPECT_NE(m.find("'spin batch'"), std::string::npos) << m;
      EXPECT_NE(m.find("stuck in pass 'wait for host'"), std::string::npos) << m;
    }
    auto waited = std::chrono::steady_clock::now() - t0;
    // Let the kernel finish, once it has started (under load its first workgroup may start late).
    for (auto w0 = std::chrono::steady_clock::now(); words[1] == 0 && std::chrono::steady_clock::now() - w0 < std::chrono::seconds(10);)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    words[0] = 1;
    std::atomic_thread_fence(std::memory_order_seq_cst);
    EXPECT_TRUE(timed_out) << "the kernel cannot finish before the host sets its flag";
    EXPECT_LT(waited, std::chrono::seconds(2)) << "the wait did not stop at the timeout";
  }  // the destructor waits for the kernel before freeing anything
  EXPECT_FALSE(ctx().device_lost());
  std::vector<uvec4> results = out.download<uvec4>(ctx(), size_t(groups) * 64);
  uint32_t most_polls = 0;
  for (const uvec4& r : results) most_polls = std::max(most_polls, r.w);
  EXPECT_GT(most_polls, 0u) << "the kernel polled the flag";
  std::vector<uvec4> keys(4, uvec4(1u));
  std::vector<uvec4> r = unit_dispatch<uvec4, uvec4>("tests/rng_probe", keys, 4, 8);
  EXPECT_EQ(r[0], rng_hash(1u, 1u, 1u, 1u));
}

// lavapipe (gallivm, Mesa 22.3) silently ends the loops of a shader invocation once they have run
// 65535 iterations in all. Kernels must keep each invocation's total loop work below that and
// split longer work across invocations or dispatches; this test notices if a Mesa update changes it.
TEST_F(Submit, LavapipeCapsLoopsAt65535Iterations) {
  if (ctx().info().driver_name != "llvmpipe") GTEST_SKIP() << "not lavapipe";
  const vk::ComputePipeline& spin = spin_pipeline(pipelines());
  vk::Buffer flag(ctx(), 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "flag");
  vk::Buffer out(ctx(), 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "out");
  vk::CommandBatch batch(ctx(), "loop cap");
  batch.dispatch(spin, {vk::Binding::storage(flag), vk::Binding::storage(out)}, hash_rounds(1, 100000), 1);
  batch.submit_and_wait();
  uvec4 r = out.download<uvec4>(ctx(), 1)[0];
  EXPECT_EQ(r.w, 65535u) << "lavapipe's loop cap changed: update docs/architecture.md";
  // The budget is per invocation, shared by all its loops: two loops of 40000 and a 100 x 1000
  // nest are cut short too.
  for (uint32_t mode : {2u, 3u}) {
    vk::CommandBatch b2(ctx(), "loop cap " + std::to_string(mode));
    UnitDispatchParams p = hash_rounds(1, mode == 2u ? 40000u : 100u);
    p.param1 = mode;
    b2.dispatch(spin, {vk::Binding::storage(flag), vk::Binding::storage(out)}, p, 1);
    b2.submit_and_wait();
    uint32_t done = out.download<uvec4>(ctx(), 1)[0].w;
    EXPECT_GT(done, 65000u) << "mode " << mode;
    EXPECT_LE(done, 65535u) << "mode " << mode << ": loops no longer share one budget; update docs/architecture.md";
  }
}

}  // namespace
}  // namespace icvk::test

namespace icvk::test {
namespace {

class Grid : public GpuTest {};

// More workgroups than the device allows in x: groups_2d_for spreads them over y, and the flat
// index (shaders/lib/invocation.glsl) visits every invocation exactly once.
TEST_F(Grid, TwoDimensionalGridsCoverEveryInvocationOnce) {
  vk::PipelineDesc desc;
  desc.shader = &test_shader("tests/grid_probe");
  desc.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  desc.push_constant_size = sizeof(gpu::UnitDispatchParams);
  desc.local_size_x = 1;  // so that a small count already passes the x limit
  const vk::ComputePipeline& pipeline = pipelines().get(desc);
  const uint32_t limit = ctx().info().max_workgroup_count[0];
  const uint32_t count = limit + 1000;
  vk::Buffer in(ctx(), 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "unused");
  vk::Buffer out(ctx(), (size_t{count} + 64) * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "indices");
  gpu::UnitDispatchParams p{};
  p.count = count;
  vk::CommandBatch batch(ctx(), "grid");
  batch.fill_buffer(out, 0u);
  batch.barrier();
  const vk::CommandBatch::GroupGrid grid = batch.groups_2d_for(pipeline, count);
  EXPECT_EQ(grid.x, limit);
  EXPECT_EQ(grid.y, 2u);
  EXPECT_THROW((void)batch.groups_for(pipeline, count), std::invalid_argument);
  batch.begin_pass("grid");
  batch.dispatch(pipeline, {vk::Binding::storage(in), vk::Binding::storage(out)}, p, grid.x, grid.y);
  batch.end_pass();
  batch.submit_and_wait();
  const std::vector<uint32_t> v = out.download<uint32_t>(ctx(), size_t{count} + 64);
  for (uint32_t i = 0; i < count; ++i) ASSERT_EQ(v[i], i + 1) << "invocation " << i;
  for (uint32_t i = count; i < count + 64; ++i) ASSERT_EQ(v[i], 0u) << "past the count: " << i;
}

}  // namespace
}  // namespace icvk::test
