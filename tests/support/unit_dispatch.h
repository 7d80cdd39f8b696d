#pragma once
// The unit-dispatch helper: upload inputs, run one small test kernel that calls a shared
// function, read the outputs back. Tests then compare them with the same shared function
// evaluated on the CPU. Kernels follow shaders/tests/unit_dispatch.glsl: binding 0 input
// storage buffer, binding 1 output storage buffer, push constants UnitDispatchParams with
// params.count = number of output items (one invocation each).
#include <cmath>
#include <cstring>
#include <algorithm>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "shared/types.h"
#include "support/gpu_env.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/pipeline.h"

namespace icvk::test_shaders {
const EmbeddedShader* find(std::string_view name);
}

namespace icvk::test {

inline const EmbeddedShader& test_shader(std::string_view name) {
  const EmbeddedShader* s = test_shaders::find(name);
  if (!s) throw std::invalid_argument("no embedded test shader '" + std::string(name) + "'");
  return *s;
}

// Runs `kernel` with `invocations` threads (params.count) and returns `outputs` items of Out.
// A non-empty input must hold at least one item per invocation.
template <class Out, class In = uint32_t>
std::vector<Out> unit_dispatch(std::string_view kernel, std::span<const In> input, uint32_t invocations, size_t outputs,
                               gpu::UnitDispatchParams params = {}) {
  if (!input.empty() && input.size() < invocations)
    throw std::invalid_argument("unit_dispatch of '" + std::string(kernel) + "': " + std::to_string(invocations) +
                                " invocations but " + std::to_string(input.size()) + " input items");
  GpuEnv& env = gpu_env();
  vk::Context& ctx = *env.ctx;
  vk::PipelineDesc desc;
  desc.shader = &test_shader(kernel);
  desc.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
  desc.push_constant_size = sizeof(gpu::UnitDispatchParams);
  const vk::ComputePipeline& pipeline = env.pipelines->get(desc);

  // Inputs may be empty (generator kernels): bind a small dummy buffer then.
  vk::Buffer in(ctx, std::max<VkDeviceSize>(input.size_bytes(), 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                vk::MemoryUse::DeviceLocal, "unit input");
  if (!input.empty()) in.upload(ctx, input);
  vk::Buffer out(ctx, std::max<VkDeviceSize>(outputs * sizeof(Out), 16), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                 vk::MemoryUse::DeviceLocal, "unit output");

  params.count = invocations;
  vk::CommandBatch batch(ctx, std::string(kernel));
  batch.fill_buffer(out, 0xDEADBEEFu);  // unwritten outputs stand out
  batch.barrier();
  batch.begin_pass(kernel);
  batch.dispatch(pipeline, {vk::Binding::storage(in), vk::Binding::storage(out)}, params, batch.groups_for(pipeline, invocations));
  batch.end_pass();
  batch.submit_and_wait();
  return out.download<Out>(ctx, outputs);
}

// |a - b| within n units in the last place of max(|a|, |b|, scale). With scale 1 this is "n ulp
// at unit scale", the right yardstick for components of unit vectors, where a component near 0
// inherits the absolute rounding error of its neighbours.
inline bool within_ulps(float a, float b, float n, float scale) {
  float m = std::max({std::fabs(a), std::fabs(b), scale});
  float ulp = std::nextafter(m, INFINITY) - m;
  return std::fabs(a - b) <= n * ulp;
}

}  // namespace icvk::test
