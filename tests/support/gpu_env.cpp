#include "support/gpu_env.h"

#include <iostream>

namespace icvk::test {

namespace {
GpuEnv g_env;
}

GpuEnv& gpu_env() {
  if (!g_env.ctx) {
    vk::ContextOptions o;
    o.validation = true;
    o.sync_validation = true;
    g_env.ctx = std::make_unique<vk::Context>(o);
    g_env.pipelines = std::make_unique<vk::PipelineLibrary>(*g_env.ctx);
    std::cerr << "[gpu] device: " << g_env.ctx->info().name << " (" << g_env.ctx->info().driver_name << ")\n";
  }
  return g_env;
}

void shutdown_gpu_env() {
  g_env.pipelines.reset();
  g_env.ctx.reset();
}

void GpuTest::SetUp() { messages_before_ = ctx().validation_counts().total(); }

uint32_t GpuTest::acknowledge_validation_messages() {
  uint32_t now = ctx().validation_counts().total();
  uint32_t seen = now - messages_before_;
  messages_before_ = now;
  return seen;
}

void GpuTest::TearDown() {
  uint32_t now = ctx().validation_counts().total();
  if (now != messages_before_) {
    std::string all;
    for (const std::string& m : ctx().validation_messages()) all += m + "\n";
    ADD_FAILURE() << (now - messages_before_) << " validation message(s) during this test:\n" << all;
  }
}

}  // namespace icvk::test

// Tears the environment down before static destruction, in the order Vulkan requires.
int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  int rc = RUN_ALL_TESTS();
  icvk::test::shutdown_gpu_env();
  return rc;
}
