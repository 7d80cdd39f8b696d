// The layout probe: the GPU writes a sentinel into every component of every field of every
// shared struct, and copies every push-constant field back; each must land at (or come from)
// the field's C++ offsetof, and nothing may land in C++ padding.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "support/gpu_env.h"
#include "support/unit_dispatch.h"
#include "util/gpu_layout.h"
#include "vk/buffer.h"
#include "vk/commands.h"

namespace icvk::test {
namespace {

constexpr uint32_t k_fill = 0xA5A5A5A5u;  // what the probe must leave untouched
constexpr uint32_t k_push_fill = 0x5A5A5A5Au;

using LayoutProbe = GpuTest;

TEST_F(LayoutProbe, EveryFieldOfEveryStructLandsAtItsOffset) {
  auto layouts = struct_layouts();
  ASSERT_FALSE(layouts.empty());

  vk::PipelineDesc desc;
  desc.shader = &test_shader("tests/layout_probe");
  desc.bindings.assign(layouts.size() + 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  desc.push_constant_size = sizeof(gpu::UnitDispatchParams);
  desc.local_size_x = 1;
  const vk::ComputePipeline& pipeline = pipelines().get(desc);

  // The push block: every component of every field holds its sentinel.
  const StructLayout& push_layout = layouts[0];
  ASSERT_EQ(push_layout.name, "UnitDispatchParams");
  std::vector<uint32_t> push_words(sizeof(gpu::UnitDispatchParams) / 4, 0);
  for (uint32_t f = 0; f < push_layout.fields.size(); ++f)
    for (uint32_t c = 0; c < push_layout.fields[f].components; ++c)
      push_words[push_layout.fields[f].offset / 4 + c] = probe_sentinel(push_layout.index, f, c);
  gpu::UnitDispatchParams push;
  std::memcpy(&push, push_words.data(), sizeof push);

  vk::Buffer push_copy(ctx(), 4 * 4 * 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "push copy");
  std::vector<vk::Buffer> outs;
  for (const StructLayout& s : layouts) {
    outs.emplace_back(ctx(), s.size, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, std::string(s.name));
    std::vector<uint32_t> fill(s.size / 4, k_fill);
    outs.back().upload(ctx(), fill.data(), s.size);
  }
  std::vector<uint32_t> push_fill(4 * 64, k_push_fill);
  push_copy.upload(ctx(), push_fill.data(), push_fill.size() * 4);

  std::vector<vk::Binding> bindings = {vk::Binding::storage(push_copy)};
  for (const vk::Buffer& b : outs) bindings.push_back(vk::Binding::storage(b));
  vk::CommandBatch batch(ctx(), "layout probe");
  batch.begin_pass("layout probe");
  batch.dispatch(pipeline, bindings, &push, sizeof push, 1);
  batch.end_pass();
  batch.submit_and_wait();

  size_t checked = 0;
  for (size_t si = 0; si < layouts.size(); ++si) {
    const StructLayout& s = layouts[si];
    std::vector<uint32_t> words = outs[si].download<uint32_t>(ctx(), s.size / 4);
    std::vector<bool> is_field(words.size(), false);
    for (uint32_t f = 0; f < s.fields.size(); ++f) {
      const FieldLayout& field = s.fields[f];
      for (uint32_t c = 0; c < field.components; ++c) {
        size_t w = field.offset / 4 + c;
        is_field[w] = true;
        EXPECT_EQ(words[w], probe_sentinel(s.index, f, c))
            << s.name << "." << field.name << "[" << c << "] at byte " << field.offset + 4 * c
            << ": the GPU wrote it elsewhere (std430 and C++ layouts differ)";
        ++checked;
      }
    }
    for (size_t w = 0; w < words.size(); ++w) {
      if (!is_field[w]) {
        EXPECT_EQ(words[w], k_fill) << s.name << ": the GPU wrote into C++ padding at byte " << 4 * w;
      }
    }
  }

  std::vector<uint32_t> copied = push_copy.download<uint32_t>(ctx(), 4 * 64);
  for (uint32_t f = 0; f < push_layout.fields.size(); ++f)
    for (uint32_t c = 0; c < push_layout.fields[f].components; ++c) {
      EXPECT_EQ(copied[4 * f + c], probe_sentinel(push_layout.index, f, c))
          << "push constant " << push_layout.name << "." << push_layout.fields[f].name << "[" << c << "]";
      ++checked;
    }
  std::cerr << "layout probe checked " << checked << " components in " << layouts.size() << " structs\n";
}

// The probe copies one push-constant block; a second push struct needs a probe of its own.
TEST(LayoutProbeCoverage, OnePushConstantStruct) {
  int push_structs = 0;
  for (const StructLayout& s : struct_layouts()) push_structs += s.push_constant ? 1 : 0;
  EXPECT_EQ(push_structs, 1) << "extend shaders/tests/layout_probe.comp to copy the new push-constant block";
}

}  // namespace
}  // namespace icvk::test
