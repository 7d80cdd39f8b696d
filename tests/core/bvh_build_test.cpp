// The binned-SAH builder of src/accel/bvh_build.h: a valid tree (every primitive once, tight
// bounds, small leaves, depth-first order), the same tree at any thread count, a lower SAH cost
// than a median split, and termination on degenerate input.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "accel/bvh_build.h"

namespace {
using icvk::Aabb;
using icvk::Bvh2;
using icvk::Bvh2Node;
using icvk::BvhBuildSettings;

Aabb triangle_box(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  Aabb box;
  box.grow(a);
  box.grow(b);
  box.grow(c);
  return box;
}

// Triangles with vertices within `size` of a centre uniform in [0,1)^3, then scaled and offset.
std::vector<Aabb> random_triangles(uint32_t n, float size, uint32_t seed, float scale = 1.0f, float offset = 0.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), jitter(-1.0f, 1.0f);
  std::vector<Aabb> out;
  out.reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    const glm::vec3 centre(unit(rng), unit(rng), unit(rng));
    glm::vec3 v[3];
    for (glm::vec3& p : v) p = (centre + size * glm::vec3(jitter(rng), jitter(rng), jitter(rng))) * scale + offset;
    out.push_back(triangle_box(v[0], v[1], v[2]));
  }
  return out;
}

// A scene where SAH matters: dense clusters of small triangles, a sparse background and a few
// large triangles.
std::vector<Aabb> clustered_triangles(uint32_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  std::vector<glm::vec3> clusters(12);
  std::vector<float> spread(clusters.size());
  for (std::size_t k = 0; k < clusters.size(); ++k) {
    clusters[k] = glm::vec3(unit(rng), unit(rng), unit(rng)) * 100.0f;
    spread[k] = 0.2f + 3.0f * unit(rng);
  }
  std::vector<Aabb> out;
  out.reserve(n);
  for (uint32_t i = 0; i < n; ++i) {
    const float kind = unit(rng);
    glm::vec3 centre;
    float size = 0.05f;
    if (kind < 0.85f) {
      const std::size_t k = static_cast<std::size_t>(unit(rng) * static_cast<float>(clusters.size())) % clusters.size();
      centre = clusters[k] + spread[k] * glm::vec3(normal(rng), normal(rng), normal(rng));
    } else {
      centre = glm::vec3(unit(rng), unit(rng), unit(rng)) * 100.0f;
      if (kind > 0.998f) size = 10.0f;
    }
    glm::vec3 v[3];
    for (glm::vec3& p : v) p = centre + size * glm::vec3(normal(rng), normal(rng), normal(rng));
    out.push_back(triangle_box(v[0], v[1], v[2]));
  }
  return out;
}

bool same_box(const Aabb& a, const Aabb& b) { return a.lo == b.lo && a.hi == b.hi; }

std::string box_str(const Aabb& b) {
  return "[" + std::to_string(b.lo.x) + "," + std::to_string(b.lo.y) + "," + std::to_string(b.lo.z) + " .. " +
         std::to_string(b.hi.x) + "," + std::to_string(b.hi.y) + "," + std::to_string(b.hi.z) + "]";
}

struct TreeStats {
  uint32_t depth = 0;
  uint32_t leaves = 0;
};

// Checks every structural promise of build_bvh2; `stats` gets depth and leaf count.
::testing::AssertionResult valid_tree(const Bvh2& bvh, const std::vector<Aabb>& prims, uint32_t max_leaf,
                                      TreeStats* stats = nullptr) {
  const std::size_t n = prims.size();
  if (n == 0) {
    if (!bvh.nodes.empty() || !bvh.prim_indices.empty()) return ::testing::AssertionFailure() << "empty input, non-empty tree";
    return ::testing::AssertionSuccess();
  }
  if (bvh.prim_indices.size() != n)
    return ::testing::AssertionFailure() << bvh.prim_indices.size() << " indices for " << n << " primitives";
  std::vector<int> seen(n, 0);
  for (uint32_t p : bvh.prim_indices) {
    if (p >= n) return ::testing::AssertionFailure() << "index " << p << " out of range";
    if (seen[p]++ != 0) return ::testing::AssertionFailure() << "primitive " << p << " appears twice";
  }
  std::vector<int> covered(n, 0);  // each position of prim_indices in exactly one leaf

  // Pre-order traversal (left first) must visit the nodes as 0, 1, 2, ...
  TreeStats st;
  std::vector<std::pair<uint32_t, uint32_t>> stack{{0u, 1u}};
  uint32_t expected = 0;
  const auto count = static_cast<uint32_t>(bvh.nodes.size());
  while (!stack.empty()) {
    const auto [i, depth] = stack.back();
    stack.pop_back();
    if (i != expected) return ::testing::AssertionFailure() << "node " << i << " visited in place of " << expected;
    ++expected;
    if (i >= count) return ::testing::AssertionFailure() << "node " << i << " out of range";
    st.depth = std::max(st.depth, depth);
    const Bvh2Node& node = bvh.nodes[i];
    Aabb u;
    if (node.is_leaf()) {
      ++st.leaves;
      if (node.prim_count > max_leaf)
        return ::testing::AssertionFailure() << "leaf " << i << " holds " << node.prim_count << " > " << max_leaf;
      if (static_cast<std::size_t>(node.first_prim) + node.prim_count > n)
        return ::testing::AssertionFailure() << "leaf " << i << " range out of bounds";
      for (uint32_t k = node.first_prim; k < node.first_prim + node.prim_count; ++k) {
        if (covered[k]++ != 0) return ::testing::AssertionFailure() << "position " << k << " in two leaves";
        u.grow(prims[bvh.prim_indices[k]]);
      }
    } else {
      if (node.child[0] != i + 1)
        return ::testing::AssertionFailure() << "node " << i << ": child[0] = " << node.child[0] << ", not parent+1";
      if (node.child[1] <= node.child[0] || node.child[1] >= count)
        return ::testing::AssertionFailure() << "node " << i << ": bad child[1] = " << node.child[1];
      u.grow(bvh.nodes[node.child[0]].bounds);
      u.grow(bvh.nodes[node.child[1]].bounds);
      stack.emplace_back(node.child[1], depth + 1);
      stack.emplace_back(node.child[0], depth + 1);
    }
    if (!same_box(u, node.bounds))
      return ::testing::AssertionFailure() << "node " << i << " bounds " << box_str(node.bounds)
                                           << " are not the union " << box_str(u);
  }
  if (expected != count) return ::testing::AssertionFailure() << "only " << expected << " of " << count << " nodes reachable";
  for (std::size_t k = 0; k < n; ++k)
    if (covered[k] != 1) return ::testing::AssertionFailure() << "position " << k << " in no leaf";
  if (stats) *stats = st;
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult bitwise_equal(const Bvh2& a, const Bvh2& b) {
  if (a.prim_indices != b.prim_indices) return ::testing::AssertionFailure() << "prim_indices differ";
  if (a.nodes.size() != b.nodes.size())
    return ::testing::AssertionFailure() << a.nodes.size() << " vs " << b.nodes.size() << " nodes";
  const auto bits = [](const Aabb& x) {
    return std::vector<uint32_t>{std::bit_cast<uint32_t>(x.lo.x), std::bit_cast<uint32_t>(x.lo.y),
                                 std::bit_cast<uint32_t>(x.lo.z), std::bit_cast<uint32_t>(x.hi.x),
                                 std::bit_cast<uint32_t>(x.hi.y), std::bit_cast<uint32_t>(x.hi.z)};
  };
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    const Bvh2Node &x = a.nodes[i], &y = b.nodes[i];
    if (bits(x.bounds) != bits(y.bounds) || x.child[0] != y.child[0] || x.child[1] != y.child[1] ||
        x.first_prim != y.first_prim || x.prim_count != y.prim_count)
      return ::testing::AssertionFailure() << "node " << i << " differs";
  }
  return ::testing::AssertionSuccess();
}

// Baseline: object-median split on the longest centroid axis until a node fits in a leaf.
Bvh2 median_bvh(const std::vector<Aabb>& prims, uint32_t max_leaf) {
  Bvh2 bvh;
  bvh.prim_indices.resize(prims.size());
  std::iota(bvh.prim_indices.begin(), bvh.prim_indices.end(), 0u);
  std::function<void(uint32_t, uint32_t)> build = [&](uint32_t begin, uint32_t end) {
    const auto index = static_cast<uint32_t>(bvh.nodes.size());
    bvh.nodes.emplace_back();
    Aabb bounds, cbounds;
    for (uint32_t i = begin; i < end; ++i) {
      bounds.grow(prims[bvh.prim_indices[i]]);
      cbounds.grow(prims[bvh.prim_indices[i]].centroid());
    }
    bvh.nodes[index].bounds = bounds;
    if (end - begin <= max_leaf) {
      bvh.nodes[index].first_prim = begin;
      bvh.nodes[index].prim_count = end - begin;
      return;
    }
    const glm::vec3 e = cbounds.hi - cbounds.lo;
    const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    const uint32_t mid = begin + (end - begin) / 2;
    std::nth_element(bvh.prim_indices.begin() + begin, bvh.prim_indices.begin() + mid, bvh.prim_indices.begin() + end,
                     [&](uint32_t a, uint32_t b) { return prims[a].centroid()[axis] < prims[b].centroid()[axis]; });
    build(begin, mid);
    bvh.nodes[index].child[0] = index + 1;
    bvh.nodes[index].child[1] = static_cast<uint32_t>(bvh.nodes.size());
    build(mid, end);
  };
  build(0, static_cast<uint32_t>(prims.size()));
  return bvh;
}

// The SAH cost computed independently, by recursion in double.
double reference_sah(const Bvh2& bvh, const BvhBuildSettings& s) {
  const auto area = [](const Aabb& b) {
    const glm::dvec3 e = glm::dvec3(b.hi) - glm::dvec3(b.lo);
    return e.x * e.y + e.y * e.z + e.z * e.x;
  };
  const double root = area(bvh.nodes[0].bounds);
  std::function<double(uint32_t)> cost = [&](uint32_t i) -> double {
    const Bvh2Node& n = bvh.nodes[i];
    const double w = area(n.bounds) / root;
    if (n.is_leaf()) return static_cast<double>(s.intersection_cost) * n.prim_count * w;
    return static_cast<double>(s.traversal_cost) * w + cost(n.child[0]) + cost(n.child[1]);
  };
  return cost(0);
}

BvhBuildSettings with_threads(uint32_t threads, BvhBuildSettings s = {}) {
  s.threads = threads;
  return s;
}

TEST(BvhBuild, EmptyInputGivesEmptyTree) {
  const Bvh2 bvh = icvk::build_bvh2({});
  EXPECT_TRUE(bvh.nodes.empty());
  EXPECT_TRUE(bvh.prim_indices.empty());
  EXPECT_EQ(icvk::sah_cost(bvh), 0.0f);
}

TEST(BvhBuild, OnePrimitiveIsOneLeaf) {
  const std::vector<Aabb> prims{triangle_box({0, 0, 0}, {1, 0, 0}, {0, 1, 0})};
  const Bvh2 bvh = icvk::build_bvh2(prims);
  ASSERT_EQ(bvh.nodes.size(), 1u);
  EXPECT_TRUE(bvh.nodes[0].is_leaf());
  EXPECT_EQ(bvh.nodes[0].prim_count, 1u);
  EXPECT_EQ(bvh.prim_indices, std::vector<uint32_t>{0});
  EXPECT_TRUE(valid_tree(bvh, prims, 4));
  EXPECT_FLOAT_EQ(icvk::sah_cost(bvh), 1.0f);
}

TEST(BvhBuild, TwoPrimitives) {
  // Far apart: splitting (1 + 2 * small area) beats one leaf (2).
  const std::vector<Aabb> apart{triangle_box({0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}),
                                triangle_box({10, 10, 10}, {10.1f, 10, 10}, {10, 10.1f, 10})};
  const Bvh2 split = icvk::build_bvh2(apart);
  EXPECT_TRUE(valid_tree(split, apart, 4));
  EXPECT_EQ(split.nodes.size(), 3u);
  // Overlapping: one leaf is cheaper.
  const std::vector<Aabb> overlapping{triangle_box({0, 0, 0}, {1, 0, 0}, {0, 1, 0}),
                                      triangle_box({0.01f, 0, 0}, {1, 0, 0}, {0, 1, 0})};
  const Bvh2 leaf = icvk::build_bvh2(overlapping);
  EXPECT_TRUE(valid_tree(leaf, overlapping, 4));
  EXPECT_EQ(leaf.nodes.size(), 1u);
  // max_leaf_size 1 forces the split.
  BvhBuildSettings one;
  one.max_leaf_size = 1;
  const Bvh2 forced = icvk::build_bvh2(overlapping, one);
  EXPECT_TRUE(valid_tree(forced, overlapping, 1));
  EXPECT_EQ(forced.nodes.size(), 3u);
}

TEST(BvhBuild, RandomSoupIsValidForManySettings) {
  const std::vector<Aabb> prims = random_triangles(20000, 0.01f, 1);
  for (uint32_t bins : {2u, 8u, 32u, 64u}) {
    for (uint32_t max_leaf : {1u, 2u, 4u, 8u}) {
      BvhBuildSettings s;
      s.bins = bins;
      s.max_leaf_size = max_leaf;
      s.threads = 2;
      SCOPED_TRACE("bins " + std::to_string(bins) + ", max leaf " + std::to_string(max_leaf));
      const Bvh2 bvh = icvk::build_bvh2(prims, s);
      TreeStats st;
      EXPECT_TRUE(valid_tree(bvh, prims, max_leaf, &st));
      EXPECT_LT(st.depth, 64u);
    }
  }
}

TEST(BvhBuild, OutOfRangeSettingsAreClamped) {
  const std::vector<Aabb> prims = random_triangles(3000, 0.01f, 2);
  BvhBuildSettings s;
  s.bins = 0;           // at least 2 bins
  s.max_leaf_size = 0;  // at least 1 primitive per leaf
  const Bvh2 bvh = icvk::build_bvh2(prims, s);
  EXPECT_TRUE(valid_tree(bvh, prims, 1));
  s.bins = 1u << 20;  // at most 1024 bins
  s.max_leaf_size = 4;
  EXPECT_TRUE(valid_tree(icvk::build_bvh2(prims, s), prims, 4));
}

TEST(BvhBuild, LeafCostDecidesSmallNodes) {
  // Four separated primitives fit one leaf; whether it splits depends on the traversal cost.
  const std::vector<Aabb> prims{triangle_box({0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}),
                                triangle_box({5, 0, 0}, {5.1f, 0, 0}, {5, 0.1f, 0}),
                                triangle_box({0, 5, 0}, {0.1f, 5, 0}, {0, 5.1f, 0}),
                                triangle_box({5, 5, 0}, {5.1f, 5, 0}, {5, 5.1f, 0})};
  BvhBuildSettings expensive;
  expensive.traversal_cost = 1000.0f;
  const Bvh2 leaf = icvk::build_bvh2(prims, expensive);
  EXPECT_TRUE(valid_tree(leaf, prims, 4));
  EXPECT_EQ(leaf.nodes.size(), 1u);
  const Bvh2 split = icvk::build_bvh2(prims);
  EXPECT_TRUE(valid_tree(split, prims, 4));
  EXPECT_EQ(split.nodes.size(), 7u);  // separated boxes: one per leaf
}

TEST(BvhBuild, SameTreeAtAnyThreadCount) {
  // Large enough for parallel binning and subtree tasks; signed zeros on some coordinates catch
  // bounds merged in a thread-dependent order (min(-0, +0) depends on the order).
  std::vector<Aabb> prims = clustered_triangles(150000, 7);
  const std::vector<Aabb> extra = random_triangles(50000, 0.002f, 8);
  prims.insert(prims.end(), extra.begin(), extra.end());
  for (std::size_t i = 0; i < prims.size(); i += 97) {
    prims[i].lo.x = (i / 97) % 2 ? 0.0f : -0.0f;
    prims[i].hi.x = std::max(prims[i].hi.x, 0.0f);
    prims[i].lo.y = (i / 97) % 3 ? 0.0f : -0.0f;
    prims[i].hi.y = std::max(prims[i].hi.y, 0.0f);
  }
  const Bvh2 reference = icvk::build_bvh2(prims, with_threads(1));
  ASSERT_TRUE(valid_tree(reference, prims, 4));
  for (uint32_t threads : {2u, 4u, 7u, 0u}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    EXPECT_TRUE(bitwise_equal(reference, icvk::build_bvh2(prims, with_threads(threads))));
  }
  // The same for the degenerate path (median splits).
  const std::vector<Aabb> same(20000, triangle_box({1, 2, 3}, {2, 2, 3}, {1, 3, 3}));
  const Bvh2 same_ref = icvk::build_bvh2(same, with_threads(1));
  ASSERT_TRUE(valid_tree(same_ref, same, 4));
  for (uint32_t threads : {2u, 4u, 7u}) {
    SCOPED_TRACE("identical primitives, threads " + std::to_string(threads));
    EXPECT_TRUE(bitwise_equal(same_ref, icvk::build_bvh2(same, with_threads(threads))));
  }
}

TEST(BvhBuild, SahCostMatchesReference) {
  const std::vector<Aabb> prims = clustered_triangles(5000, 3);
  for (float tc : {1.0f, 0.3f}) {
    BvhBuildSettings s;
    s.traversal_cost = tc;
    s.intersection_cost = 2.0f;
    const Bvh2 bvh = icvk::build_bvh2(prims, s);
    ASSERT_TRUE(valid_tree(bvh, prims, 4));
    const double ref = reference_sah(bvh, s);
    EXPECT_NEAR(static_cast<double>(icvk::sah_cost(bvh, s)), ref, 1e-5 * ref);
  }
}

TEST(BvhBuild, SahBeatsMedianSplit) {
  struct Case {
    const char* name;
    std::vector<Aabb> prims;
    double max_ratio;  // SAH cost / median-split cost must stay below this
  };
  // Measured: 0.76 and 0.63.
  const std::vector<Case> cases{{"uniform soup", random_triangles(100000, 0.005f, 11), 0.85},
                                {"clustered", clustered_triangles(100000, 12), 0.75}};
  for (const Case& c : cases) {
    const Bvh2 sah = icvk::build_bvh2(c.prims);
    const Bvh2 median = median_bvh(c.prims, 4);
    ASSERT_TRUE(valid_tree(sah, c.prims, 4));
    ASSERT_TRUE(valid_tree(median, c.prims, 4));
    const double sah_cost = static_cast<double>(icvk::sah_cost(sah));
    const double median_cost = static_cast<double>(icvk::sah_cost(median));
    std::cout << "[ bvh ] " << c.name << ": SAH cost " << sah_cost << ", median split " << median_cost << " (ratio "
              << sah_cost / median_cost << ")\n";
    EXPECT_LT(sah_cost, c.max_ratio * median_cost) << c.name;
  }
}

TEST(BvhBuild, IdenticalPrimitivesTerminate) {
  const std::vector<Aabb> same(5000, triangle_box({1, 2, 3}, {2, 2, 3}, {1, 3, 3}));
  for (uint32_t max_leaf : {1u, 4u}) {
    BvhBuildSettings s;
    s.max_leaf_size = max_leaf;
    const Bvh2 bvh = icvk::build_bvh2(same, s);
    TreeStats st;
    EXPECT_TRUE(valid_tree(bvh, same, max_leaf, &st));
    EXPECT_LE(st.depth, 16u);  // median splits: log2(5000) + 1
  }
}

TEST(BvhBuild, DegenerateInputsGiveValidTrees) {
  std::vector<std::pair<std::string, std::vector<Aabb>>> cases;
  // Equal centroids, different sizes.
  {
    std::vector<Aabb> v;
    for (int i = 1; i <= 3000; ++i) {
      const float r = 0.001f * static_cast<float>(i);
      v.push_back(Aabb{glm::vec3(5.0f - r), glm::vec3(5.0f + r)});
    }
    cases.emplace_back("nested boxes", std::move(v));
  }
  // Points: zero-area boxes, all at one place (the root has no area), then on a line.
  cases.emplace_back("coincident points", std::vector<Aabb>(2000, Aabb{glm::vec3(1.0f), glm::vec3(1.0f)}));
  {
    std::vector<Aabb> v;
    for (int i = 0; i < 3000; ++i) {
      const glm::vec3 p(0.25f * static_cast<float>(i % 700), 0.0f, 0.0f);
      v.push_back(Aabb{p, p});
    }
    cases.emplace_back("points on a line", std::move(v));
  }
  // Centroids spread over many orders of magnitude: SAH peels few primitives per split.
  {
    std::vector<Aabb> v;
    for (int i = 0; i < 3000; ++i) {
      const float x = std::ldexp(1.0f, -(i % 120));
      v.push_back(Aabb{glm::vec3(x, 0.0f, 0.0f), glm::vec3(x * 1.0001f, 1.0f, 1.0f)});
    }
    cases.emplace_back("exponential spacing", std::move(v));
  }
  cases.emplace_back("tiny extents", random_triangles(20000, 1e-7f, 21));
  cases.emplace_back("offset 1e5, size 1e-3", random_triangles(20000, 0.001f, 22, 1.0f, 1e5f));
  cases.emplace_back("scale 1e4, offset 1e5", random_triangles(20000, 0.001f, 23, 1e4f, 1e5f));
  cases.emplace_back("scale 1e-3", random_triangles(20000, 0.001f, 24, 1e-3f));
  cases.emplace_back("scale 1e-3, offset 1e5", random_triangles(20000, 0.01f, 25, 1e-3f, 1e5f));
  {
    // Half identical, half random, and one huge primitive.
    std::vector<Aabb> v(10000, triangle_box({0.5f, 0.5f, 0.5f}, {0.6f, 0.5f, 0.5f}, {0.5f, 0.6f, 0.5f}));
    const std::vector<Aabb> r = random_triangles(10000, 0.01f, 26);
    v.insert(v.end(), r.begin(), r.end());
    v.push_back(Aabb{glm::vec3(-1e6f), glm::vec3(1e6f)});
    cases.emplace_back("mixed", std::move(v));
  }
  for (const auto& [name, prims] : cases) {
    SCOPED_TRACE(name);
    for (uint32_t threads : {1u, 2u}) {
      const Bvh2 bvh = icvk::build_bvh2(prims, with_threads(threads));
      TreeStats st;
      EXPECT_TRUE(valid_tree(bvh, prims, 4, &st));
      EXPECT_TRUE(std::isfinite(icvk::sah_cost(bvh)));
      EXPECT_LT(st.depth, 400u);
    }
  }
}

TEST(BvhBuild, RejectsEmptyPrimitiveBounds) {
  std::vector<Aabb> prims = random_triangles(10, 0.1f, 5);
  prims[3] = Aabb{};
  EXPECT_THROW(icvk::build_bvh2(prims), std::invalid_argument);
}

// A printout, not an assertion: run with --gtest_filter='BvhBuild.Timing*' to see it.
TEST(BvhBuild, TimingPrintout) {
  const std::vector<Aabb> prims = random_triangles(400000, 0.002f, 99);
  Bvh2 first;
  for (uint32_t threads : {1u, 2u}) {
    double best_ms = 1e30;
    Bvh2 bvh;
    for (int rep = 0; rep < 3; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      bvh = icvk::build_bvh2(prims, with_threads(threads));
      const auto t1 = std::chrono::steady_clock::now();
      best_ms = std::min(best_ms, std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::cout << "[ bvh ] 400k triangles, " << threads << " thread(s): " << best_ms << " ms (best of 3), "
              << bvh.nodes.size() << " nodes, SAH cost " << icvk::sah_cost(bvh) << "\n";
    if (threads == 1) first = std::move(bvh);
    else EXPECT_TRUE(bitwise_equal(first, bvh));
  }
}

}  // namespace
