// The run-time description of the shared structs (src/util/gpu_layout.h), which the GPU layout
// probe walks: it must describe a sane std430 layout, and the sentinels the probe writes must be
// unambiguous and survive any driver's float handling.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>

#include "util/gpu_layout.h"

namespace {
using icvk::FieldLayout;
using icvk::StructLayout;

// Every shared struct's size is a multiple of this, so arrays of it have no tail padding.
constexpr size_t k_struct_size_multiple = 16;
// Vulkan's guaranteed minimum of maxPushConstantsSize.
constexpr size_t k_max_push_constant_bytes = 128;
// Every component is a 4-byte scalar.
constexpr size_t k_scalar_bytes = 4;

// std430 base alignment of a vector of `components` 4-byte scalars.
size_t std430_alignment(uint32_t components) { return components == 1 ? 4 : components == 2 ? 8 : 16; }

// There is something to check, and the structs appear in ICVK_ALL_STRUCTS order.
TEST(StructLayouts, ListsEveryStructInOrder) {
  const auto layouts = icvk::struct_layouts();
  ASSERT_FALSE(layouts.empty());
  std::set<std::string> names;
  for (size_t i = 0; i < layouts.size(); ++i) {
    EXPECT_EQ(layouts[i].index, i) << layouts[i].name;
    EXPECT_FALSE(layouts[i].fields.empty()) << layouts[i].name;
    EXPECT_TRUE(names.insert(std::string(layouts[i].name)).second) << "duplicate struct " << layouts[i].name;
  }
  EXPECT_EQ(layouts.front().name, "UnitDispatchParams");
  EXPECT_TRUE(layouts.front().push_constant);
}

// Fields in increasing offset order, not overlapping, inside the struct, std430-aligned, with
// 1..4 components; size a multiple of 16. A violation would make the probe read the wrong bytes.
TEST(StructLayouts, FieldsAreOrderedDisjointAndInside) {
  for (const StructLayout& s : icvk::struct_layouts()) {
    SCOPED_TRACE(std::string(s.name));
    EXPECT_EQ(s.size % k_struct_size_multiple, 0u);
    size_t end_of_previous = 0;
    for (const FieldLayout& f : s.fields) {
      SCOPED_TRACE(std::string(f.name));
      EXPECT_GE(f.components, 1u);
      EXPECT_LE(f.components, 4u);
      EXPECT_GE(f.offset, end_of_previous) << "overlaps or precedes the previous field";
      EXPECT_EQ(f.offset % std430_alignment(f.components), 0u);
      end_of_previous = f.offset + f.components * k_scalar_bytes;
      EXPECT_LE(end_of_previous, s.size);
    }
  }
}

// Push-constant blocks must fit every conforming device.
TEST(StructLayouts, PushConstantsFitTheGuaranteedMinimum) {
  int push_constant_structs = 0;
  for (const StructLayout& s : icvk::struct_layouts()) {
    if (!s.push_constant) continue;
    EXPECT_LE(s.size, k_max_push_constant_bytes) << s.name;
    ++push_constant_structs;
  }
  EXPECT_GT(push_constant_structs, 0);
}

// Sentinels: distinct across every (struct, field, component) the probe writes, so a value read
// back names exactly where it came from; and a normal float in [0.5, 1), so no driver flushes
// or canonicalises it on its way through a float field.
TEST(StructLayouts, ProbeSentinelsAreDistinctNormalFloats) {
  std::set<uint32_t> seen;
  int count = 0;
  const auto layouts = icvk::struct_layouts();
  for (uint32_t si = 0; si < layouts.size(); ++si) {
    for (uint32_t fi = 0; fi < layouts[si].fields.size(); ++fi) {
      for (uint32_t c = 0; c < layouts[si].fields[fi].components; ++c) {
        const uint32_t v = icvk::probe_sentinel(si, fi, c);
        EXPECT_TRUE(seen.insert(v).second) << "sentinel of " << layouts[si].name << "." << layouts[si].fields[fi].name
                                           << "[" << c << "] repeats";
        const float f = std::bit_cast<float>(v);
        EXPECT_EQ(std::fpclassify(f), FP_NORMAL) << v;
        EXPECT_GE(f, 0.5f) << v;
        EXPECT_LT(f, 1.0f) << v;
        ++count;
      }
    }
  }
  EXPECT_GT(count, 0);
}

}  // namespace
