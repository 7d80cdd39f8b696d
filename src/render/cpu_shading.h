// cpu_shading.h: the shared shading and path-tracing code (shaders/shared/path_tracer.h) compiled
// for the CPU, reading the scene from SceneTables bound on the calling thread.
#pragma once
#include "accel/cpu_trace.h"
#include "render/scene_tables.h"
#include "shared/features.h"

namespace icvk {

struct CpuShadingTexels {
  const gpu::GpuMaterial* materials = nullptr;
  const gpu::GpuLight* lights = nullptr;
  const glm::uvec4* normals = nullptr;
  const gpu::GpuMedium* media = nullptr;
  uint32_t media_count = 0;
  const float* media_data = nullptr;
};

inline thread_local CpuShadingTexels t_cpu_shading;

// Binds `tables` (BVH and shading data) on this thread while alive.
class CpuShadingBinding {
 public:
  explicit CpuShadingBinding(const SceneTables& tables) : bvh_(tables.bvh), saved_(t_cpu_shading) {
    t_cpu_shading = {tables.materials.data(), tables.lights.data(), tables.shading_normals.data(), tables.media.data(),
                     (tables.feature_mask & gpu::k_feature_media) ? static_cast<uint32_t>(tables.media.size()) : 0u,
                     tables.media_data.data()};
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
inline GpuMedium scene_medium(glm::uint i) { return t_cpu_shading.media[i]; }
inline glm::uint scene_medium_count() { return t_cpu_shading.media_count; }
inline float scene_media_data(glm::uint i) { return t_cpu_shading.media_data[i]; }
}  // namespace icvk::gpu

// The CPU twin always carries the media code (a run-time branch on the feature mask costs the CPU
// nothing), and every C++ file sees the shared code the same way.
#define ICVK_MEDIA 1
// ... and the gather's stratified light samples (shared/ic_gather.h), unused by a plain path.
#define ICVK_LIGHT_STRATA 1

#include "shared/path_tracer.h"
