#pragma once
// The GPU test environment: one Vulkan context per test process (ctest runs each test in its own
// process), with the validation layer and synchronization validation on. GpuTest fails any test
// during which a validation message arrived.
#include <gtest/gtest.h>

#include <memory>

#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk::test {

struct GpuEnv {
  std::unique_ptr<vk::Context> ctx;
  std::unique_ptr<vk::PipelineLibrary> pipelines;
};

// The process-wide environment, created on first use.
GpuEnv& gpu_env();
// Destroys it (pipelines, then the device); main() calls this after the tests.
void shutdown_gpu_env();

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;
  vk::Context& ctx() { return *gpu_env().ctx; }
  vk::PipelineLibrary& pipelines() { return *gpu_env().pipelines; }
  // For tests that provoke validation messages on purpose: accept those seen so far.
  uint32_t acknowledge_validation_messages();

 public:
  static uint32_t acknowledged() { return acknowledged_; }

 private:
  uint32_t messages_before_ = 0;
  static uint32_t acknowledged_;  // provoked on purpose, over the whole process
};

}  // namespace icvk::test
