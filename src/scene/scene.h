// scene.h: the scene as plain data, independent of any file format or GPU layout.
// Loaded by src/scene/scene_loader.h; flattened for the GPU by host/ and for the CPU reference by
// src/render/. Documented for users in docs/scene-format.md.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace icvk {

// The largest image a camera (scene file or `icvk render --resolution`) may ask for.
constexpr uint32_t k_max_image_side = 16384;
constexpr uint64_t k_max_image_pixels = uint64_t{1} << 26;

struct Camera {
  glm::vec3 position{0.0f, 0.0f, 1.0f};
  glm::vec3 forward{0.0f, 0.0f, -1.0f};  // unit length
  glm::vec3 up{0.0f, 1.0f, 0.0f};        // unit length, orthogonal to forward
  float vertical_fov_deg = 45.0f;        // full vertical angle, in (0, 180)
  uint32_t width = 512;
  uint32_t height = 512;
};

// The reflection models (docs/materials.md has the formulas; shaders/shared/bsdf.h evaluates them).
enum class MaterialType : uint32_t {
  diffuse = 0,    // Lambert: albedo / pi
  conductor = 1,  // GGX metal: Schlick Fresnel from F0 = specular (per channel), alpha = roughness^2
  plastic = 2,    // glTF 2.0 metallic-roughness (its appendix B): Lambert base under a GGX dielectric
                  // layer, F0 = 0.04 * specular (KHR_materials_specular's colour) scaled by
                  // specular_weight, mixed with the metal lobe (F0 = albedo) by metallic
  phong = 3,      // modified Phong (Lafortune & Willems 1994): albedo / pi + specular (n+2)/(2 pi) cos^n
};
inline constexpr uint32_t k_material_type_count = 4;

// An image a material samples: 8-bit RGBA rows from the top, as decoded (colour textures in sRGB,
// data textures linear: the material's use decides, glTF 2.0 §3.9.2).
struct Texture {
  std::string name;  // the file or "<file>#images[i]", for messages and --stats
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgba;  // 4 * width * height
  bool repeat_s = true;       // wrap: repeat, or clamp to edge (mirrored repeat is read as repeat)
  bool repeat_t = true;
  bool nearest = false;       // magnification filter nearest, else bilinear
};

// A material's use of a texture: which one (-1: none) and its UV transform
// (KHR_texture_transform: uv' = T(offset) R(rotation) S(scale) uv).
struct TextureRef {
  int32_t texture = -1;
  glm::vec2 offset{0.0f};
  float rotation = 0.0f;  // radians, counter-clockwise in UV space
  glm::vec2 scale{1.0f};
  float strength = 1.0f;  // normal maps: glTF normalTexture.scale
  bool used() const { return texture >= 0; }
};

struct Material {
  std::string name;
  MaterialType type = MaterialType::diffuse;
  glm::vec3 albedo{0.8f};    // diffuse reflectance / glTF base colour / Phong kd, each channel in [0, 1]
  glm::vec3 emission{0.0f};  // emitted radiance, from the front face only (counter-clockwise winding)
  glm::vec3 specular{1.0f};  // conductor: F0; plastic: specular colour (1 = F0 0.04); phong: ks
  float roughness = 0.5f;    // conductor, plastic: perceptual roughness r in [0, 1], alpha = r^2
  float metallic = 0.0f;     // plastic: glTF metallic in [0, 1]
  float specular_weight = 1.0f;  // plastic: KHR_materials_specular specularFactor (0: pure Lambert)
  float exponent = 0.0f;     // phong: the lobe's exponent n >= 0
  // Textures (glTF): base colour (sRGB, times albedo), metallic-roughness (linear: G roughness,
  // B metallic, times the factors), tangent-space normal map, emissive (sRGB, times emission).
  TextureRef base_color_texture, metallic_roughness_texture, normal_texture, emissive_texture;
  // A later issue adds a participating medium here; docs/scene-format.md reserves "medium".

  bool glossy() const { return type != MaterialType::diffuse; }
  // Slot s of the four above, in that order (shared/texture_layout.h's k_slot_*).
  const TextureRef& texture(uint32_t slot) const {
    return slot == 0 ? base_color_texture : slot == 1 ? metallic_roughness_texture : slot == 2 ? normal_texture : emissive_texture;
  }
};
inline constexpr uint32_t k_texture_slots = 4;

// The lobe a material renders with: a plastic with no specular (KHR_materials_specular
// specularFactor 0) and no metal is exactly Lambertian, and costs no glossy code.
inline MaterialType effective_type(const Material& m) {
  if (m.type == MaterialType::plastic && m.specular_weight == 0.0f && m.metallic == 0.0f) return MaterialType::diffuse;
  return m.type;
}

// A homogeneous participating medium (docs/media.md; shaders/shared/media.h samples it): per-channel
// scattering and absorption coefficients in 1/(scene unit), a Henyey-Greenstein phase function,
// and where it is. Media do not overlap: the loader refuses that, so a point is in at most one.
enum class MediumBounds : uint32_t { box = 0, everywhere = 1 };  // shared/media.h k_medium_*
// A heterogeneous medium's density: a dense grid of voxels that fills the medium's box, voxel
// (i, j, k) holding the density at its centre (trilinear between centres, 0 outside). The
// coefficients are density times sigma_s and sigma_a.
struct DensityGrid {
  std::string source;          // "cloud.vdb#density", for messages and --stats
  glm::uvec3 dims{0u};         // voxels per axis
  std::vector<float> values;   // dims.x * dims.y * dims.z, x fastest; each finite and >= 0
  float max_value = 0.0f;
  bool empty() const { return values.empty(); }
};
inline constexpr uint64_t k_max_grid_voxels = uint64_t{1} << 24;  // 64 MiB of floats, over all grids
// The kernels' majorant bricks (voxels a side) and the most bricks their walk takes along a ray
// (shared/media.h k_max_bricks_per_ray; render/media_tables.h k_media_brick_voxels).
inline constexpr uint32_t k_grid_brick_voxels = 8;
inline constexpr uint32_t k_max_grid_bricks_per_ray = 512;

struct Medium {
  std::string name;          // "fog", for messages and --stats
  glm::vec3 sigma_s{0.0f};   // scattering coefficient, each channel >= 0
  glm::vec3 sigma_a{0.0f};   // absorption coefficient, each channel >= 0
  float g = 0.0f;            // Henyey-Greenstein asymmetry in (-1, 1); 0 is isotropic
  MediumBounds bounds = MediumBounds::everywhere;
  glm::vec3 box_min{0.0f}, box_max{0.0f};  // MediumBounds::box: the axis-aligned box, min < max
  DensityGrid density;                      // empty: homogeneous (always with MediumBounds::box)
  glm::vec3 sigma_t() const { return sigma_s + sigma_a; }
  bool heterogeneous() const { return !density.empty(); }
  // It scatters or absorbs somewhere: a medium that does not is no feature and has no GPU entry.
  bool participates() const {
    const glm::vec3 t = sigma_t();
    return glm::max(t.x, glm::max(t.y, t.z)) > 0.0f && (!heterogeneous() || density.max_value > 0.0f);
  }
};
inline constexpr size_t k_max_scene_media = 8;  // shared/media.h k_max_media

struct RenderSettings {
  uint32_t spp = 64;             // samples per pixel of the path tracer
  uint32_t max_depth = 8;        // path vertices after the camera ray
  uint32_t rr_start_depth = 3;   // Russian roulette from this depth on
  uint32_t seed = 0;
  uint32_t texture_budget_mb = 256;  // device memory for textures; larger ones are halved to fit
};

// A triangle soup. Triangle t has vertices positions[3t], [3t+1], [3t+2] (counter-clockwise seen
// from its front), optional shading normals at the same indices, and material material_ids[t].
struct Scene {
  std::string name;                   // the file's stem: "cornell-box"
  std::filesystem::path source;       // the file it was loaded from
  Camera camera;
  std::vector<Material> materials;
  std::vector<glm::vec3> positions;   // 3 per triangle
  std::vector<glm::vec3> normals;     // empty, or 3 per triangle (unit length)
  std::vector<uint32_t> material_ids; // 1 per triangle, < materials.size()
  std::vector<glm::vec2> uvs;         // empty, or 3 per triangle (glTF TEXCOORD_0)
  std::vector<glm::vec4> tangents;    // empty, or 3 per triangle: xyz unit tangent, w bitangent sign (glTF TANGENT)
  std::vector<Texture> textures;      // what materials' TextureRefs index
  std::vector<Camera> cameras;        // every camera the file defines (glTF); `camera` is the chosen one
  glm::vec3 sky_radiance{0.0f};       // uniform environment radiance seen by rays that escape
  std::vector<Medium> media;          // participating media (none: a surface-only scene)
  bool camera_framed = false;         // the camera came from framed_camera(), not the file
  RenderSettings settings;
  size_t dropped_degenerate = 0;      // zero-area triangles dropped while loading
  // What the file has that icvk ignores (glTF: unsupported extensions, alpha modes, lights), one
  // whole line each naming the file; the commands print them to stderr.
  std::vector<std::string> warnings;

  size_t triangle_count() const { return material_ids.size(); }
  // r names one of this scene's textures.
  bool has_texture(const TextureRef& r) const { return r.used() && static_cast<size_t>(r.texture) < textures.size(); }
};

// Which effects a scene calls for. Passes and specialization constants follow from it, so a scene
// never pays for code it does not need.
struct SceneFeatures {
  bool has_sky = false;                 // sky_radiance is non-zero
  bool has_emissive_triangles = false;  // some triangle's material emits
  uint32_t emissive_triangle_count = 0;
  bool has_shading_normals = false;     // some triangle has interpolated vertex normals
  bool has_diffuse = false;             // some triangle's material has a Lambert part: irradiance records
  // Which glossy lobes triangles use, by MaterialType (index 0, diffuse, unused): each one's code
  // is compiled into the kernels only when a triangle uses it.
  bool has_lobe[k_material_type_count] = {};
  bool has_glossy() const { return has_lobe[1] || has_lobe[2] || has_lobe[3]; }
  bool has_textures = false;     // a material triangles use samples a texture (and there are UVs)
  bool has_normal_maps = false;  // ... has a normal map (and there are tangents)
  uint32_t media_count = 0;      // media that scatter or absorb (sigma_t > 0 in some channel)
  uint32_t media_grid_count = 0;  // ... of them with a density grid (heterogeneous)
  bool has_media() const { return media_count > 0; }
};

// A hash of what light transport in the scene depends on: triangles (positions, shading normals,
// material ids), materials (albedo, emission) and the sky; not the camera. Byte-order fixed, so
// the same scene hashes alike everywhere (cache files store it).
uint64_t scene_content_hash(const Scene& scene);

SceneFeatures scene_features(const Scene& scene);
// Human-readable list, e.g. {"sky", "emissive-triangles (2)"}; {"none"} for a scene with no
// light and no shading normals (it loads, and renders black).
std::vector<std::string> feature_names(const SceneFeatures& features);

}  // namespace icvk
