// The preview's frame budget: slices sized from the last slice's time.
#include "util/slice_budget.h"

#include <gtest/gtest.h>

#include <limits>

namespace icvk {
namespace {

TEST(SliceBudget, WithoutABudgetOneSliceTakesEverything) {
  SliceBudget b;
  EXPECT_FALSE(b.enabled());
  EXPECT_EQ(b.next("direct", 262144, 64, 4096), 262144u);
  EXPECT_EQ(b.next("direct", 0, 64, 4096), 0u);
}

TEST(SliceBudget, FirstSliceIsTheGuessThenScaledToTheBudget) {
  SliceBudget b(50.0);
  EXPECT_EQ(b.next("ic records", 1000, 1, 16), 16u);
  b.timed("ic records", 16, 40.0);  // 50/40 of 16
  EXPECT_DOUBLE_EQ(b.target_units("ic records"), 20.0);
  EXPECT_EQ(b.next("ic records", 1000, 1, 16), 20u);
  EXPECT_EQ(b.next("ic records", 7, 1, 16), 7u);  // the rest, when it fits
  EXPECT_DOUBLE_EQ(b.last_ms(), 40.0);
  // Each kind of work keeps its own size.
  EXPECT_EQ(b.next("direct", 1 << 20, 64, 4096), 4096u);
}

TEST(SliceBudget, StepsAreAtMostDoubledOrHalved) {
  SliceBudget b(50.0);
  b.timed("x", 10, 1.0);
  EXPECT_DOUBLE_EQ(b.target_units("x"), 20.0);
  b.timed("x", 20, 1000.0);  // a compile in the first dispatch
  EXPECT_DOUBLE_EQ(b.target_units("x"), 10.0);
}

// A dispatch with a fixed cost (T = 12 ms + 1.5 ms a unit, the record kernel on lavapipe): the
// slices settle where they take the budget, not at one unit.
TEST(SliceBudget, SettlesWhereASliceTakesTheBudgetDespiteAFixedCost) {
  SliceBudget b(20.0);
  uint64_t n = b.next("records", 100000, 1, 8);
  for (int i = 0; i < 40; ++i) {
    b.timed("records", n, 12.0 + 1.5 * static_cast<double>(n));
    n = b.next("records", 100000, 1, 8);
  }
  EXPECT_GE(n, 4u);
  EXPECT_LE(n, 7u);  // 12 + 1.5 n = 20 at n = 5.3
}

// Slices are whole granules: a target of 1.6 records gives slices of 1 record, which are full
// slices (not the rest of the work), so they can grow again.
TEST(SliceBudget, RoundedDownSlicesStillCountAsFull) {
  SliceBudget b(20.0);
  b.timed("records", 1, 12.5);  // target 1.6
  EXPECT_EQ(b.next("records", 1000, 1, 8), 1u);
  b.timed("records", 1, 10.0);  // twice the budget's room: target 2
  EXPECT_EQ(b.next("records", 1000, 1, 8), 2u);
}

TEST(SliceBudget, TheLastPartialSliceDoesNotShrinkTheNext) {
  SliceBudget b(10.0);
  b.timed("splat", 640, 10.0);
  EXPECT_EQ(b.next("splat", 64, 64, 64), 64u);  // the rest of the image
  b.timed("splat", 64, 1.0);
  EXPECT_EQ(b.next("splat", 100000, 64, 64), 640u);
  b.timed("splat", 640, 10.0);
  EXPECT_EQ(b.next("splat", 64, 64, 64), 64u);
  b.timed("splat", 64, 100.0);  // ... unless it overran
  EXPECT_EQ(b.next("splat", 100000, 64, 64), 320u);
  EXPECT_EQ(b.next("splat", 10, 64, 64), 10u);  // the last, partial granule
}

TEST(SliceBudget, AbsurdTimingsAreIgnored) {
  SliceBudget b(10.0);
  b.timed("x", 0, 5.0);
  b.timed("x", 10, -1.0);
  b.timed("x", 10, std::numeric_limits<double>::infinity());
  EXPECT_EQ(b.target_units("x"), 0.0);
}

}  // namespace
}  // namespace icvk
