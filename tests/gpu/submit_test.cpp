// Submission: GPU timestamps per named pass, and a fence timeout that names the stuck pass
// instead of blocking forever.
#include <gtest/gtest.h>

#include <chrono>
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

using Submit = GpuTest;

TEST_F(Submit, TimestampsLandInTheTimingTablePerPass) {
  const vk::ComputePipeline& spin = spin_pipeline(pipelines());
  vk::Buffer in(ctx(), 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "in");
  vk::Buffer out(ctx(), 4096 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "out");
  vk::TimingTable timings;
  for (int run = 0; run < 2; ++run) {
    vk::CommandBatch batch(ctx(), "timed", &timings);
    UnitDispatchParams p{};
    p.count = 4096;
    p.param0 = 200;
    batch.begin_pass("short");
    batch.dispatch(spin, {vk::Binding::storage(in), vk::Binding::storage(out)}, p, vk::CommandBatch::groups_for(spin, p.count));
    batch.end_pass();
    batch.barrier();
    p.param0 = 4000;
    batch.begin_pass("long");
    batch.dispatch(spin, {vk::Binding::storage(in), vk::Binding::storage(out)}, p, vk::CommandBatch::groups_for(spin, p.count));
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
  EXPECT_GT(l->total_ms, s->total_ms) << "20x the work should take longer:\n" << timings.format();
  std::cerr << timings.format();
}

// A kernel that runs far longer than the timeout: submit_and_wait must give up with an error
// naming the pass, and the context must stay usable once the GPU is done.
TEST_F(Submit, TimeoutNamesTheStuckPass) {
  const vk::ComputePipeline& spin = spin_pipeline(pipelines());
  vk::Buffer in(ctx(), 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "in");
  vk::Buffer out(ctx(), 64 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "out");
  UnitDispatchParams p{};
  p.count = 64;
  p.param0 = 3'000'000;  // about 0.15 s on lavapipe: 30x the timeout
  {
    vk::CommandBatch batch(ctx(), "spin batch");
    batch.begin_pass("spin forever");
    batch.dispatch(spin, {vk::Binding::storage(in), vk::Binding::storage(out)}, p, 1);
    batch.end_pass();
    auto t0 = std::chrono::steady_clock::now();
    try {
      batch.submit_and_wait(std::chrono::milliseconds(5));
      GTEST_SKIP() << "the device finished 3M hash rounds in under 5 ms; no timeout to test";
    } catch (const vk::GpuTimeoutError& e) {
      std::string m = e.what();
      EXPECT_NE(m.find("'spin batch'"), std::string::npos) << m;
      EXPECT_NE(m.find("stuck in pass 'spin forever'"), std::string::npos) << m;
    }
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2)) << "the wait did not stop at the timeout";
  }  // the batch's destructor waits for the GPU to finish before freeing anything
  EXPECT_FALSE(ctx().hung());
  std::vector<uvec4> keys(4, uvec4(1u));
  std::vector<uvec4> r = unit_dispatch<uvec4, uvec4>("tests/rng_probe", keys, 8);
  EXPECT_EQ(r[0], rng_hash(1u, 1u, 1u, 1u));
}

}  // namespace
}  // namespace icvk::test
