// Prints the first (cold) and later (warm) dispatch times of every embedded test kernel, the
// figures behind DESIGN.md §5's advice. Not a test: nothing is asserted. Run it twice, once with
// MESA_SHADER_CACHE_DISABLE=true to see LLVM's compile time on lavapipe, once with a warm
// MESA_SHADER_CACHE_DIR.
#include <chrono>
#include <cstdio>
#include <exception>
#include <span>

#include "shared/types.h"
#include "util/embedded_shader.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace icvk::test_shaders {
std::span<const EmbeddedShader> all();
}

int main() try {
  using namespace icvk;
  vk::Context ctx;
  vk::PipelineLibrary lib(ctx);
  vk::Buffer a(ctx, 1 << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "a");
  vk::Buffer b(ctx, 1 << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "b");
  std::printf("device: %s\n%-24s %14s %14s %14s\n", ctx.info().name.c_str(), "kernel", "create ms", "1st dispatch", "2nd dispatch");
  for (const EmbeddedShader& s : test_shaders::all()) {
    if (s.name == "tests/layout_probe" || s.name == "tests/resource_probe") continue;  // other binding layouts
    vk::PipelineDesc d;
    d.shader = &s;
    d.bindings = {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER};
    d.push_constant_size = sizeof(gpu::UnitDispatchParams);
    auto t0 = std::chrono::steady_clock::now();
    const vk::ComputePipeline& p = lib.get(d);
    double create_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    double ms[2];
    for (double& t : ms) {
      gpu::UnitDispatchParams params{};
      params.count = 64;
      params.param0 = 4;
      params.param1 = s.name == "tests/spin" ? 0 : 4;  // spin: hash rounds, not the flag wait
      auto s0 = std::chrono::steady_clock::now();
      vk::CommandBatch batch(ctx, std::string(s.name));
      batch.dispatch(p, {vk::Binding::storage(a), vk::Binding::storage(b)}, params, 1);
      batch.submit_and_wait();
      t = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count();
    }
    std::printf("%-24s %14.2f %14.2f %14.2f\n", std::string(s.name).c_str(), create_ms, ms[0], ms[1]);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "dispatch_bench: %s\n", e.what());
  return 1;
}
