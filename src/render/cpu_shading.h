// cpu_shading.h: the shared shading and path-tracing code (shaders/shared/path_tracer.h) compiled
// for the CPU, reading the scene from SceneTables bound on the calling thread.
#pragma once
#include "accel/cpu_trace.h"
#include "render/scene_tables.h"

namespace icvk {

struct CpuShadingTexels {
  const gpu::GpuMaterial* materials = nullptr;
  const gpu::GpuLight* lights = nullptr;
  const glm::uvec4* normals = nullptr;
};

inline thread_local CpuShadingTexels t_cpu_shading;

// Binds `tables` (BVH and shading data) on this thread while alive.
class CpuShadingBinding {
 public:
  explicit CpuShadingBinding(const SceneTables& tables) : bvh_(tables.bvh), saved_(t_cpu_shading) {
    t_cpu_shading = {tables.materials.data(), tables.lights.data(), tables.shading_normals.data()};
  }
  ~CpuShadingBinding() { t_cpu_shading = saved_; }
  CpuShadingBinding(const CpuShadingBinding&) = delete;
  CpuShadingBinding& operator=(const CpuShadingBinding&) = delete;

 private:
  CpuSceneBinding bvh_;
  CpuShadingTexels saved_;
};

}  // namespace icvk

namespace icvk::gpu {
inline GpuMaterial scene_material(glm::uint id) { return t_cpu_shading.materials[id]; }
inline GpuLight scene_light(glm::uint index) { return t_cpu_shading.lights[index]; }
inline glm::uvec4 scene_data_texel(glm::uint index) { return t_cpu_shading.normals[index]; }
}  // namespace icvk::gpu

#include "shared/path_tracer.h"
