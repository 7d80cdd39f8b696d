// bvh_build.cpp: binned-SAH BVH construction after I. Wald, "On fast construction of SAH-based
// bounding volume hierarchies", IEEE Symposium on Interactive Ray Tracing 2007.
//
// Each node bins its primitives' centroids into `bins` equal intervals of the node's centroid
// bounds on every axis, sweeps the bins from both ends to cost all bins-1 planes per axis, and
// partitions an array of (box, primitive index) references in place at the cheapest plane; the
// final order of the references is Bvh2::prim_indices. Large subtrees are built by
// further threads into their own node arrays, spliced in depth-first order afterwards; large
// nodes bin in fixed chunks that threads share. The tree never depends on the thread count: every
// reduction runs over the same chunks merged in the same order, and the node order is the
// depth-first order whichever thread built a subtree.
#include "accel/bvh_build.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstddef>
#include <future>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <utility>

namespace icvk {
namespace {

// Nodes with at least this many primitives bin in chunks of k_chunk primitives, whether or not
// other threads help, so that their bins are merged in the same order at any thread count
// (min/max of -0.0f and +0.0f depends on the order).
constexpr uint32_t k_chunk = 4096;
constexpr uint32_t k_parallel_bin_min = 4 * k_chunk;
// A subtree with fewer primitives than this is built by the thread that built its parent:
// starting a thread costs more than building it.
constexpr uint32_t k_task_min = 4096;
// More bins than this never pays off; the limit keeps the per-thread scratch small.
constexpr uint32_t k_max_bins = 1024;
constexpr uint32_t k_no_parent = std::numeric_limits<uint32_t>::max();

// Costs are compared in double: areas of boxes with 1e9-sized coordinates times primitive counts
// would overflow float.
double half_area_d(const Aabb& b) {
  if (b.empty()) return 0.0;
  const double x = static_cast<double>(b.hi.x) - static_cast<double>(b.lo.x);
  const double y = static_cast<double>(b.hi.y) - static_cast<double>(b.lo.y);
  const double z = static_cast<double>(b.hi.z) - static_cast<double>(b.lo.z);
  return x * y + y * z + z * x;
}

struct Bin {
  Aabb bounds;
  uint32_t count = 0;
};

// Maps a centroid coordinate to its bin on one axis. Binning and partitioning both call it, so
// the partition puts exactly the binned primitives on each side.
struct BinGrid {
  glm::vec3 lo{0.0f};
  glm::vec3 scale{0.0f};
  bool usable[3] = {false, false, false};  // false: no extent (or too small to divide by) here
  uint32_t bins = 0;

  uint32_t index(float c, int axis) const {
    float f = (c - lo[axis]) * scale[axis];
    // Clamp in float before converting (out-of-range conversion is undefined); NaN goes to 0.
    f = f > 0.0f ? f : 0.0f;
    const float top = static_cast<float>(bins - 1);
    f = f < top ? f : top;
    return static_cast<uint32_t>(f);
  }
};

BinGrid make_grid(const Aabb& cbounds, uint32_t bins) {
  BinGrid g;
  g.lo = cbounds.lo;
  g.bins = bins;
  for (int a = 0; a < 3; ++a) {
    const float extent = cbounds.hi[a] - cbounds.lo[a];
    const float scale = static_cast<float>(bins) / extent;
    g.usable[a] = extent > 0.0f && std::isfinite(scale);
    g.scale[a] = g.usable[a] ? scale : 0.0f;
  }
  return g;
}

struct SplitChoice {
  int axis = -1;      // -1: no plane has primitives on both sides
  uint32_t bin = 0;   // the left side is bins [0, bin)
  double cost = std::numeric_limits<double>::infinity();  // sum of area * count of both sides
};

// Per-thread scratch, allocated once per thread rather than per node.
struct Scratch {
  std::vector<Bin> bins;        // 3 * bins; all empty between nodes
  std::vector<uint64_t> used;   // 3 * words bits: the non-empty bins, so that small nodes (most
                                // bins empty) cost and clear only those
  std::vector<Bin> chunk_bins;  // chunks * 3 * bins, for nodes binned in chunks
  std::vector<double> right_cost;
  std::vector<uint32_t> occupied;  // indices of the non-empty bins of one axis, ascending
};

// The builder partitions these rather than bare indices, so binning and partitioning stream
// through memory instead of gathering boxes by index.
struct Ref {
  Aabb box;
  uint32_t prim;
};

struct Item {
  uint32_t begin = 0, end = 0;
  Aabb bounds, cbounds;
  uint32_t parent = k_no_parent;
  bool right = false;   // sets the parent's child[1]
  int32_t task = -1;    // >= 0: splice the subtree that task builds (bounds unused)
};

class Builder {
 public:
  Builder(const std::vector<Aabb>& prim_bounds, const BvhBuildSettings& settings)
      : bounds_(prim_bounds.data()),
        count_(static_cast<uint32_t>(prim_bounds.size())),
        bins_(std::clamp(settings.bins, 2u, k_max_bins)),
        words_((bins_ + 63) / 64),
        max_leaf_(std::max(settings.max_leaf_size, 1u)),
        traversal_cost_(static_cast<double>(settings.traversal_cost)),
        intersection_cost_(static_cast<double>(settings.intersection_cost)),
        threads_(settings.threads != 0 ? settings.threads
                                       : std::max(std::thread::hardware_concurrency(), 1u)) {}

  Bvh2 build() {
    refs_.resize(count_);

    // Centroids and the root's bounds, in fixed chunks merged in order.
    const uint32_t chunks = (count_ + k_chunk - 1) / k_chunk;
    std::vector<Aabb> chunk_bounds(chunks), chunk_cbounds(chunks);
    std::atomic<bool> invalid{false};
    for_chunks(chunks, [&](uint32_t k) {
      const uint32_t first = k * k_chunk, last = std::min(first + k_chunk, count_);
      Aabb b, cb;
      for (uint32_t i = first; i < last; ++i) {
        const glm::vec3 c = bounds_[i].centroid();
        if (bounds_[i].empty() || !std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
          invalid.store(true, std::memory_order_relaxed);
        refs_[i] = Ref{bounds_[i], i};
        b.grow(bounds_[i]);
        cb.grow(c);
      }
      chunk_bounds[k] = b;
      chunk_cbounds[k] = cb;
    });
    if (invalid.load()) throw std::invalid_argument("build_bvh2: a primitive's bounds are empty or not finite");
    Aabb root, croot;
    for (uint32_t k = 0; k < chunks; ++k) {
      root.grow(chunk_bounds[k]);
      croot.grow(chunk_cbounds[k]);
    }
    Bvh2 out;
    out.nodes = build_subtree(0, count_, root, croot);
    out.prim_indices.resize(count_);
    for (uint32_t i = 0; i < count_; ++i) out.prim_indices[i] = refs_[i].prim;
    // The node array was reserved for the largest possible tree; give back what leaves of several
    // primitives left unused (a copy, worth it when the tree is kept).
    if (out.nodes.capacity() > out.nodes.size() + out.nodes.size() / 2) out.nodes.shrink_to_fit();
    return out;
  }

 private:
  // Builds the subtree over refs_[begin, end) into its own array, numbered from 0 in
  // depth-first order. An explicit stack, not recursion: degenerate inputs can make deep trees.
  std::vector<Bvh2Node> build_subtree(uint32_t begin, uint32_t end, const Aabb& bounds, const Aabb& cbounds) {
    Scratch scratch;
    scratch.bins.resize(3 * bins_);
    scratch.used.resize(3 * words_);
    scratch.right_cost.resize(bins_);
    scratch.occupied.resize(bins_);
    std::vector<Bvh2Node> nodes;
    nodes.reserve(2 * static_cast<std::size_t>(end - begin) - 1);  // the most a binary tree has
    std::vector<Item> stack;
    std::vector<std::future<std::vector<Bvh2Node>>> tasks;
    stack.push_back(Item{begin, end, bounds, cbounds, k_no_parent, false, -1});

    while (!stack.empty()) {
      const Item it = stack.back();
      stack.pop_back();
      if (it.task >= 0) {
        splice(nodes, it.parent, tasks[static_cast<std::size_t>(it.task)]);
        continue;
      }
      const auto index = static_cast<uint32_t>(nodes.size());
      if (it.right) nodes[it.parent].child[1] = index;
      Bvh2Node node;
      node.bounds = it.bounds;
      nodes.push_back(node);

      Item left, right;
      if (!split_node(it, scratch, left, right)) {
        nodes[index].first_prim = it.begin;
        nodes[index].prim_count = it.end - it.begin;
        continue;
      }
      // The left child is popped next, so it lands at index + 1.
      nodes[index].child[0] = index + 1;
      left.parent = right.parent = index;
      right.right = true;
      if (right.end - right.begin >= k_task_min && try_acquire()) {
        try {
          tasks.push_back(std::async(std::launch::async, [this, right] {
            const Release release{active_};
            return build_subtree(right.begin, right.end, right.bounds, right.cbounds);
          }));
          Item marker;
          marker.parent = index;
          marker.task = static_cast<int32_t>(tasks.size() - 1);
          stack.push_back(marker);
        } catch (const std::system_error&) {
          // No thread to be had: build it here.
          active_.fetch_sub(1);
          stack.push_back(right);
        }
      } else {
        stack.push_back(right);
      }
      stack.push_back(left);
    }
    return nodes;
  }

  // Appends another thread's subtree as the right child of `parent`, renumbering its children.
  void splice(std::vector<Bvh2Node>& nodes, uint32_t parent, std::future<std::vector<Bvh2Node>>& task) {
    // A waiting thread does no work, so its slot goes to whoever can start a thread meanwhile.
    active_.fetch_sub(1);
    std::vector<Bvh2Node> sub;
    try {
      sub = task.get();
    } catch (...) {
      active_.fetch_add(1);
      throw;
    }
    active_.fetch_add(1);
    const auto offset = static_cast<uint32_t>(nodes.size());
    nodes[parent].child[1] = offset;
    nodes.reserve(nodes.size() + sub.size());
    for (Bvh2Node n : sub) {
      if (!n.is_leaf()) {
        n.child[0] += offset;
        n.child[1] += offset;
      }
      nodes.push_back(n);
    }
  }

  // Decides whether `it` becomes a leaf (false) or splits it in place into `left` and `right`.
  bool split_node(const Item& it, Scratch& s, Item& left, Item& right) {
    const uint32_t count = it.end - it.begin;
    if (count == 1) return false;
    const BinGrid grid = make_grid(it.cbounds, bins_);
    if (!grid.usable[0] && !grid.usable[1] && !grid.usable[2]) {
      // All centroids coincide: no plane separates them.
      if (count <= max_leaf_) return false;
      median_split(it, left, right);
      return true;
    }

    bin_node(it.begin, it.end, grid, s);
    const SplitChoice best = choose_split(grid, s);
    Aabb left_bounds, right_bounds;
    if (best.axis >= 0) {
      const uint32_t m = occupied_bins(s, best.axis);
      const Bin* bins = &s.bins[static_cast<std::size_t>(best.axis) * bins_];
      for (uint32_t k = 0; k < m; ++k) {
        const uint32_t i = s.occupied[k];
        (i < best.bin ? left_bounds : right_bounds).grow(bins[i].bounds);
      }
    }
    clear_bins(s);
    if (best.axis < 0) {
      if (count <= max_leaf_) return false;
      median_split(it, left, right);
      return true;
    }
    if (count <= max_leaf_) {
      // Relative SAH, multiplied through by the node's area (which may be 0).
      const double area = half_area_d(it.bounds);
      const double leaf_cost = intersection_cost_ * static_cast<double>(count) * area;
      const double split_cost = traversal_cost_ * area + intersection_cost_ * best.cost;
      if (leaf_cost <= split_cost) return false;
    }

    left = Item{};
    right = Item{};
    left.bounds = left_bounds;
    right.bounds = right_bounds;
    const uint32_t mid = partition(it.begin, it.end, grid, best.axis, best.bin, left.cbounds, right.cbounds);
    left.begin = it.begin;
    left.end = mid;
    right.begin = mid;
    right.end = it.end;
    return true;
  }

  // Hoare partition of refs_[begin, end) into bins [0, plane) and the rest on `axis`, growing
  // each side's centroid bounds on the way (cheaper than keeping centroid bounds in every bin).
  uint32_t partition(uint32_t begin, uint32_t end, const BinGrid& grid, int axis, uint32_t plane, Aabb& lc,
                     Aabb& rc) {
    Ref* const base = refs_.data();
    Ref* l = base + begin;
    Ref* r = base + end;
    for (;;) {
      for (; l < r; ++l) {
        const glm::vec3 c = l->box.centroid();
        if (grid.index(c[axis], axis) >= plane) break;
        lc.grow(c);
      }
      for (; l < r; --r) {
        const glm::vec3 c = r[-1].box.centroid();
        if (grid.index(c[axis], axis) < plane) break;
        rc.grow(c);
      }
      if (l == r) break;
      std::swap(*l, r[-1]);  // both now sit on their side; the loops above take them
    }
    return static_cast<uint32_t>(l - base);
  }

  // Deterministic fallback: halves the range by centroid on the longest centroid axis, ties
  // broken by primitive index (so identical primitives split by index).
  void median_split(const Item& it, Item& left, Item& right) {
    const glm::vec3 e = it.cbounds.hi - it.cbounds.lo;
    const int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    const uint32_t mid = it.begin + (it.end - it.begin) / 2;
    Ref* const base = refs_.data();
    std::nth_element(base + it.begin, base + mid, base + it.end, [&](const Ref& a, const Ref& b) {
      const float ca = a.box.centroid()[axis], cb = b.box.centroid()[axis];
      return ca < cb || (ca == cb && a.prim < b.prim);
    });
    left = Item{};
    right = Item{};
    left.begin = it.begin;
    left.end = mid;
    right.begin = mid;
    right.end = it.end;
    for (Item* side : {&left, &right}) {
      for (uint32_t i = side->begin; i < side->end; ++i) {
        side->bounds.grow(refs_[i].box);
        side->cbounds.grow(refs_[i].box.centroid());
      }
    }
  }

  // Bins refs_[first, last) into `out` (3 * bins_), marking non-empty bins in `used` if given.
  void bin_range(uint32_t first, uint32_t last, const BinGrid& grid, Bin* out, uint64_t* used) const {
    for (uint32_t i = first; i < last; ++i) {
      const Aabb& b = refs_[i].box;
      const glm::vec3 c = b.centroid();
      for (int a = 0; a < 3; ++a) {
        if (!grid.usable[a]) continue;
        const uint32_t j = grid.index(c[a], a);
        Bin& bin = out[static_cast<uint32_t>(a) * bins_ + j];
        bin.bounds.grow(b);
        ++bin.count;
        if (used) used[static_cast<uint32_t>(a) * words_ + j / 64] |= uint64_t{1} << (j % 64);
      }
    }
  }

  // Fills s.occupied with the non-empty bins of `axis`, ascending; returns how many.
  uint32_t occupied_bins(Scratch& s, int axis) const {
    uint32_t m = 0;
    const uint64_t* used = &s.used[static_cast<std::size_t>(axis) * words_];
    for (uint32_t w = 0; w < words_; ++w)
      for (uint64_t bits = used[w]; bits != 0; bits &= bits - 1)
        s.occupied[m++] = 64 * w + static_cast<uint32_t>(std::countr_zero(bits));
    return m;
  }

  // Empties the bins that binning filled, restoring the all-empty state for the next node.
  void clear_bins(Scratch& s) const {
    for (int a = 0; a < 3; ++a) {
      const uint32_t m = occupied_bins(s, a);
      for (uint32_t k = 0; k < m; ++k) s.bins[static_cast<uint32_t>(a) * bins_ + s.occupied[k]] = Bin{};
      std::fill_n(&s.used[static_cast<std::size_t>(a) * words_], words_, uint64_t{0});
    }
  }

  void bin_node(uint32_t begin, uint32_t end, const BinGrid& grid, Scratch& s) {
    const std::size_t per_set = 3 * static_cast<std::size_t>(bins_);
    const uint32_t count = end - begin;
    if (count < k_parallel_bin_min) {
      bin_range(begin, end, grid, s.bins.data(), s.used.data());
      return;
    }
    // Fixed chunks, each into its own bins, merged in chunk order: the same sums at any thread
    // count, whichever thread binned which chunk.
    const uint32_t chunks = (count + k_chunk - 1) / k_chunk;
    s.chunk_bins.assign(chunks * per_set, Bin{});
    for_chunks(chunks, [&](uint32_t k) {
      const uint32_t first = begin + k * k_chunk, last = std::min(first + k_chunk, end);
      bin_range(first, last, grid, &s.chunk_bins[k * per_set], nullptr);
    });
    for (uint32_t k = 0; k < chunks; ++k) {
      const Bin* src = &s.chunk_bins[k * per_set];
      for (std::size_t j = 0; j < per_set; ++j) {
        s.bins[j].bounds.grow(src[j].bounds);
        s.bins[j].count += src[j].count;
      }
    }
    for (std::size_t j = 0; j < per_set; ++j)
      if (s.bins[j].count != 0) s.used[(j / bins_) * words_ + (j % bins_) / 64] |= uint64_t{1} << (j % bins_ % 64);
  }

  // Costs every plane between bins on every usable axis: a sweep from the right stores each
  // right side's area * count, a sweep from the left completes the cost. Planes with empty bins
  // between them cost the same, so only the first plane after each non-empty bin is costed (small
  // nodes leave most bins empty). Ties keep the first (lowest axis, then lowest plane), so the
  // choice is deterministic.
  SplitChoice choose_split(const BinGrid& grid, Scratch& s) const {
    SplitChoice best;
    const uint32_t* occ = s.occupied.data();
    for (int a = 0; a < 3; ++a) {
      if (!grid.usable[a]) continue;
      const Bin* bins = &s.bins[static_cast<std::size_t>(a) * bins_];
      const uint32_t m = occupied_bins(s, a);
      if (m < 2) continue;
      Aabb r;
      uint32_t rn = 0;
      for (uint32_t k = m - 1; k >= 1; --k) {
        r.grow(bins[occ[k]].bounds);
        rn += bins[occ[k]].count;
        s.right_cost[k] = half_area_d(r) * static_cast<double>(rn);
      }
      Aabb l;
      uint32_t ln = 0;
      for (uint32_t k = 1; k < m; ++k) {
        l.grow(bins[occ[k - 1]].bounds);
        ln += bins[occ[k - 1]].count;
        const double cost = half_area_d(l) * static_cast<double>(ln) + s.right_cost[k];
        if (cost < best.cost) best = SplitChoice{a, occ[k - 1] + 1, cost};
      }
    }
    return best;
  }

  // Runs fn(0 .. chunks-1) on this thread and on as many idle thread slots as there are.
  template <class Fn>
  void for_chunks(uint32_t chunks, const Fn& fn) {
    std::atomic<uint32_t> next{0};
    auto work = [&] {
      for (uint32_t k; (k = next.fetch_add(1)) < chunks;) fn(k);
    };
    std::vector<std::future<void>> helpers;
    const uint32_t wanted = std::min(chunks, threads_) - 1;
    for (uint32_t h = 0; h < wanted && try_acquire(); ++h) {
      try {
        helpers.push_back(std::async(std::launch::async, [&work, this] {
          const Release release{active_};
          work();
        }));
      } catch (const std::system_error&) {
        active_.fetch_sub(1);
        break;
      }
    }
    work();
    for (auto& h : helpers) h.get();
  }

  // Thread slots: active_ counts threads doing work, at most threads_ of them.
  bool try_acquire() {
    uint32_t n = active_.load();
    while (n < threads_) {
      if (active_.compare_exchange_weak(n, n + 1)) return true;
    }
    return false;
  }
  struct Release {
    std::atomic<uint32_t>& active;
    ~Release() { active.fetch_sub(1); }
  };

  const Aabb* bounds_;
  uint32_t count_;
  uint32_t bins_;
  uint32_t words_;  // 64-bit words of one axis' bin mask
  uint32_t max_leaf_;
  double traversal_cost_;
  double intersection_cost_;
  uint32_t threads_;
  std::vector<Ref> refs_;
  std::atomic<uint32_t> active_{1};  // the calling thread
};

}  // namespace

Bvh2 build_bvh2(const std::vector<Aabb>& prim_bounds, const BvhBuildSettings& settings) {
  if (prim_bounds.empty()) return {};
  if (prim_bounds.size() >= std::numeric_limits<uint32_t>::max() / 2)
    throw std::length_error("build_bvh2: too many primitives for 32-bit node indices");
  Builder builder(prim_bounds, settings);
  return builder.build();
}

float sah_cost(const Bvh2& bvh, const BvhBuildSettings& settings) {
  if (bvh.nodes.empty()) return 0.0f;
  const double root = half_area_d(bvh.nodes[0].bounds);
  const auto tc = static_cast<double>(settings.traversal_cost);
  const auto ic = static_cast<double>(settings.intersection_cost);
  double cost = 0.0;
  for (const Bvh2Node& n : bvh.nodes) {
    // A root without area (all primitives one point): every ray that hits it hits everything.
    const double w = root > 0.0 ? half_area_d(n.bounds) / root : 1.0;
    cost += n.is_leaf() ? ic * static_cast<double>(n.prim_count) * w : tc * w;
  }
  return static_cast<float>(cost);
}

}  // namespace icvk
