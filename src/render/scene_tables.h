// scene_tables.h: the scene as the shading code reads it (shaders/shared/shading.h): the packed
// BVH, materials, the emissive-triangle light list with its alias table, shading normals in BVH
// leaf order, and the feature mask. Built once per scene; uploaded by host/render/, read
// directly by the CPU reference renderer.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "accel/gpu_bvh.h"
#include "render/texture_tables.h"
#include "scene/scene.h"
#include "shared/types.h"

namespace icvk {

struct SceneTables {
  GpuBvh bvh;                                // triangle texel 2.w holds each triangle's light select pdf
  std::vector<gpu::GpuMaterial> materials;
  std::vector<gpu::GpuLight> lights;         // one dummy entry when the scene has none
  std::vector<gpu::GpuMedium> media;         // the media that scatter or absorb; one dummy entry without
  // Density grids (x fastest) and their bricks' majorant densities, where GpuMedium's offsets
  // point; one dummy float without.
  std::vector<float> media_data;
  // The shading data: 3 normals per BVH triangle (or one dummy texel without normals), then with
  // textures the surface attributes from surface_base on, the textures and the texture blocks.
  std::vector<glm::uvec4> shading_normals;
  uint32_t surface_base = 0;
  TextureTableStats textures;
  SceneFeatures features;
  uint32_t feature_mask = 0;                 // k_feature_* bits
  float total_light_power = 0.0f;            // sum of pi * area * luminance(emission)
  float scene_radius = 0.0f;                 // half the diagonal of the scene's bounds
  // Where the tables' coordinates start: 0, or for a scene far from the world origin a translation
  // that brings it near (exactly: scene_tables.cpp). Table position = world position - origin;
  // frame_uniforms() places the camera the same way, and record positions are in table space.
  glm::dvec3 origin{0.0};
};

SceneTables build_scene_tables(const Scene& scene);
// SceneTables::origin alone, without building the tables (the BVH).
glm::dvec3 scene_table_origin(const Scene& scene);

// Walker/Vose alias table over `weights` (finite, >= 0, positive sum): fills alias_threshold and
// alias_index of lights[i] for choose_light() (shaders/shared/shading.h), and select_pdf with the
// exact probability that choose_light() picks i (within 2^-32 of weights[i] / sum per slot).
void build_alias_table(const std::vector<double>& weights, std::vector<gpu::GpuLight>& lights);

}  // namespace icvk
