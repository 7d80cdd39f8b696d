// cpu_trace.h: the CPU oracle of the kernels' traversal. It compiles shaders/shared/bvh_traverse.h
// (the very code the kernels run) against texel arrays in memory.
//
// The shared code reads texels through two free functions; here they read the arrays bound by a
// CpuSceneBinding on the calling thread (one binding per thread; worker threads bind their own).
#pragma once
#include <glm/glm.hpp>

#include "accel/gpu_bvh.h"
#include "shared/prelude.h"

namespace icvk {

struct CpuSceneTexels {
  const glm::uvec4* nodes = nullptr;
  const glm::uvec4* triangles = nullptr;
};

inline thread_local CpuSceneTexels t_cpu_scene;

// Texel reads of the shared traversal on this thread, counted always (an increment is cheaper
// than a test): the work per ray (nodes visited, triangles tested) `icvk bench traversal` reports
// is the difference of two snapshots.
struct CpuTexelCounts {
  uint64_t node_texels = 0;
  uint64_t triangle_texels = 0;
};
inline thread_local CpuTexelCounts t_cpu_counts;

// Binds `bvh` for the shared traversal functions on this thread while alive.
class CpuSceneBinding {
 public:
  explicit CpuSceneBinding(const GpuBvh& bvh) : saved_(t_cpu_scene) {
    t_cpu_scene = {bvh.nodes.data(), bvh.triangles.data()};
  }
  ~CpuSceneBinding() { t_cpu_scene = saved_; }
  CpuSceneBinding(const CpuSceneBinding&) = delete;
  CpuSceneBinding& operator=(const CpuSceneBinding&) = delete;

 private:
  CpuSceneTexels saved_;
};

}  // namespace icvk

namespace icvk::gpu {
inline glm::uvec4 bvh_node_texel(glm::uint index) {
  ++t_cpu_counts.node_texels;
  return t_cpu_scene.nodes[index];
}
inline glm::uvec4 bvh_triangle_texel(glm::uint index) {
  ++t_cpu_counts.triangle_texels;
  return t_cpu_scene.triangles[index];
}
}  // namespace icvk::gpu

#include "shared/bvh_traverse.h"
