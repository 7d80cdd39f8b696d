#include "support/gpu_env.h"

#include <cstdlib>
#include <iostream>
#include <string>

namespace icvk::test {
namespace {
GpuEnv g_env;
}

GpuEnv& gpu_env() {
  if (!g_env.ctx) {
    vk::ContextOptions o;
    o.validation = true;
    // Synchronization validation is on for every GPU test; ICVK_TEST_SYNC_VALIDATION=0 turns it off
    // only to measure what it costs (docs/reliability.md).
    const char* sync = std::getenv("ICVK_TEST_SYNC_VALIDATION");
    o.sync_validation = !(sync && std::string(sync) == "0");
    g_env.ctx = std::make_unique<vk::Context>(o);
    g_env.pipelines = std::make_unique<vk::PipelineLibrary>(*g_env.ctx);
    std::cerr << "[gpu] device: " << g_env.ctx->info().name << " (" << g_env.ctx->info().driver_name << ")\n";
    // Messages raised while the instance and device were created belong to no test: fail here.
    if (vk::validation_messages_in_process() != 0)
      ADD_FAILURE() << vk::validation_messages_in_process() << " validation message(s) while creating the Vulkan context";
  }
  return g_env;
}

void shutdown_gpu_env() {
  g_env.pipelines.reset();
  g_env.ctx.reset();
}

uint32_t GpuTest::acknowledge_validation_messages() {
  uint32_t now = ctx().validation_counts().total();
  uint32_t seen = now - messages_before_;
  messages_before_ = now;
  acknowledged_ += seen;
  return seen;
}

void GpuTest::SetUp() { messages_before_ = ctx().validation_counts().total(); }

void GpuTest::TearDown() {
  uint32_t now = ctx().validation_counts().total();
  if (now != messages_before_) {
    std::string all;
    for (const std::string& m : ctx().validation_messages()) all += m + "\n";
    ADD_FAILURE() << (now - messages_before_) << " validation message(s) during this test:\n" << all;
  }
}

uint32_t GpuTest::acknowledged_ = 0;

}  // namespace icvk::test

// Runs the tests, then tears the Vulkan context down (pipelines, then the device) and fails the
// run if that raised validation messages (leaked objects, destruction-order mistakes) beyond
// those tests provoked on purpose.
int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  int rc = RUN_ALL_TESTS();
  icvk::test::shutdown_gpu_env();
  uint32_t unexpected = icvk::vk::validation_messages_in_process() - icvk::test::GpuTest::acknowledged();
  if (unexpected != 0) {
    std::cerr << "FAILED: " << unexpected << " validation message(s) outside the tests (context creation or teardown)\n";
    return 1;
  }
  return rc;
}
