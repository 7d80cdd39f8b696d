// Pipelines are created once per (shader, constants) and the driver's pipeline cache survives
// the process in the user's cache directory. Also prints the cold (first) and warm dispatch
// times of every test kernel: on lavapipe the first dispatch is where LLVM compiles.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "support/gpu_env.h"
#include "support/unit_dispatch.h"
#include "vk/buffer.h"
#include "vk/commands.h"

namespace icvk::test_shaders {
std::span<const EmbeddedShader> all();
}

namespace icvk::test {
namespace {
using namespace icvk::gpu;

vk::PipelineDesc unit_desc(const char* shader, uint32_t local_size = ICVK_DEFAULT_LOCAL_SIZE_X) {
  vk::PipelineDesc d;
  d.shader = &test_shader(shader);
  d.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  d.push_constant_size = sizeof(UnitDispatchParams);
  d.local_size_x = local_size;
  return d;
}

using PipelineCache = GpuTest;

TEST_F(PipelineCache, SameKeySamePipelineOtherConstantsOtherPipeline) {
  const vk::ComputePipeline& a = pipelines().get(unit_desc("tests/spin"));
  const vk::ComputePipeline& b = pipelines().get(unit_desc("tests/spin"));
  const vk::ComputePipeline& c = pipelines().get(unit_desc("tests/spin", 32));
  EXPECT_EQ(&a, &b);
  EXPECT_NE(&a, &c);
  EXPECT_EQ(c.local_size_x(), 32u);
  EXPECT_GE(pipelines().reused(), 1u);
}

TEST_F(PipelineCache, InvalidDescriptionsAreRejected) {
  vk::PipelineDesc d = unit_desc("tests/spin");
  d.constants = {{ICVK_SPEC_LOCAL_SIZE_X, 8}};
  EXPECT_THROW(pipelines().get(d), std::invalid_argument);
  EXPECT_THROW(pipelines().get(unit_desc("tests/spin", 0)), std::invalid_argument);
  d = unit_desc("tests/spin");
  d.push_constant_size = 4096;
  EXPECT_THROW(pipelines().get(d), std::invalid_argument);
}

TEST_F(PipelineCache, SavedAndReloadedFromTheCacheDirectory) {
  pipelines().get(unit_desc("tests/frame_probe"));
  ASSERT_FALSE(pipelines().cache_file().empty()) << "no cache directory (ICVK_CACHE_DIR, XDG_CACHE_HOME, HOME)";
  ASSERT_TRUE(pipelines().save());
  ASSERT_TRUE(std::filesystem::exists(pipelines().cache_file()));
  vk::PipelineLibrary second(ctx());
  EXPECT_TRUE(second.loaded_from_disk());
  EXPECT_EQ(second.cache_file(), pipelines().cache_file());
}

TEST_F(PipelineCache, CorruptCacheFileIsIgnored) {
  pipelines().get(unit_desc("tests/frame_probe"));
  ASSERT_TRUE(pipelines().save());
  std::filesystem::path f = pipelines().cache_file();
  auto original = std::filesystem::file_size(f);
  {
    std::ofstream out(f, std::ios::binary | std::ios::trunc);
    out << "this is not a pipeline cache, but it is long enough to have a header";
  }
  vk::PipelineLibrary lib(ctx());
  EXPECT_FALSE(lib.loaded_from_disk());
  EXPECT_NO_THROW(lib.get(unit_desc("tests/frame_probe")));
  EXPECT_TRUE(lib.save());  // puts a valid cache back for the tests that follow
  EXPECT_GT(original, 0u);
}

// Not a pass/fail check: the figures behind DESIGN.md §5's advice, for this build's kernels.
TEST_F(PipelineCache, ReportsColdAndWarmDispatchTimes) {
  vk::Buffer in(ctx(), 1 << 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "in");
  vk::Buffer out(ctx(), 1 << 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "out");
  for (const char* name : {"tests/rng_probe", "tests/sampling_probe", "tests/frame_probe", "tests/spin"}) {
    const vk::ComputePipeline& p = pipelines().get(unit_desc(name));
    double ms[2];
    for (double& t : ms) {
      UnitDispatchParams params{};
      params.count = 64;
      params.param0 = 4;
      params.param1 = 4;
      auto t0 = std::chrono::steady_clock::now();
      vk::CommandBatch batch(ctx(), name);
      batch.dispatch(p, {vk::Binding::storage(in), vk::Binding::storage(out)}, params, 1);
      batch.submit_and_wait();
      t = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    std::cerr << name << ": first dispatch " << ms[0] << " ms, second " << ms[1] << " ms\n";
  }
}

}  // namespace
}  // namespace icvk::test
