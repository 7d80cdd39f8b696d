// Textures as the shading code reads them (shaders/shared/textures.h, through the tables
// render/texture_tables.cpp lays out): texel addressing, bilinear and nearest filtering, repeat and
// clamp, KHR_texture_transform, sRGB decoding, the factors times the textures, normal maps; and the
// device-memory budget.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "render/cpu_shading.h"
#include "render/scene_tables.h"
#include "render/texture_tables.h"

namespace {
using namespace icvk;

// A 4x2 texture: pixel (x, y) has red 10 x + 1, green 100 + 50 y, blue 7, alpha 255.
Texture ramp() {
  Texture t;
  t.name = "ramp";
  t.width = 4;
  t.height = 2;
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 4; ++x)
      for (uint8_t c : {uint8_t(10 * x + 1), uint8_t(100 + 50 * y), uint8_t(7), uint8_t(255)}) t.rgba.push_back(c);
  return t;
}

// One textured triangle; the material's base colour samples `tex` with transform `ref`.
Scene textured_scene(const Texture& tex, TextureRef ref) {
  Scene s;
  Material m;
  m.name = "m";
  m.type = MaterialType::plastic;
  m.albedo = glm::vec3(1.0f);
  ref.texture = 0;
  m.base_color_texture = ref;
  s.materials.push_back(m);
  s.positions = {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)};
  s.material_ids = {0};
  s.uvs = {glm::vec2(0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 1.0f)};
  s.textures = {tex};
  return s;
}

// The base-colour texture's raw value (the sampler, before sRGB decoding) at uv.
glm::vec4 sample_at(const SceneTables& t, glm::vec2 uv) {
  CpuShadingBinding bind(t);
  float strength = 0.0f;
  return gpu::material_texture(t.materials[0].texture_block, gpu::k_slot_base_color, uv, glm::vec4(-1.0f), strength);
}

constexpr float k_byte = 1.0f / 255.0f;

TEST(Textures, TexelCentresReturnTheirPixels) {
  const SceneTables t = build_scene_tables(textured_scene(ramp(), {}));
  ASSERT_TRUE(t.features.has_textures);
  ASSERT_NE(t.feature_mask & gpu::k_feature_textures, 0u);
  for (uint32_t y = 0; y < 2; ++y)
    for (uint32_t x = 0; x < 4; ++x) {
      const glm::vec4 v = sample_at(t, glm::vec2((x + 0.5f) / 4.0f, (y + 0.5f) / 2.0f));
      EXPECT_NEAR(v.x, (10 * x + 1) * k_byte, 1e-6f) << x << "," << y;
      EXPECT_NEAR(v.y, (100 + 50 * y) * k_byte, 1e-6f);
      EXPECT_NEAR(v.z, 7 * k_byte, 1e-6f);
      EXPECT_NEAR(v.w, 1.0f, 1e-6f);
    }
}

TEST(Textures, BilinearBetweenCentresAndRepeatAcrossTheEdge) {
  const SceneTables t = build_scene_tables(textured_scene(ramp(), {}));
  // Halfway between the centres of pixels 1 and 2 of row 0.
  EXPECT_NEAR(sample_at(t, glm::vec2(0.5f, 0.25f)).x, 16.0f * k_byte, 1e-5f);
  // u = 0 lies halfway between pixel 3 (repeated from the left) and pixel 0.
  EXPECT_NEAR(sample_at(t, glm::vec2(0.0f, 0.25f)).x, 16.0f * k_byte, 1e-5f);
  // Repeat: u + 3 samples the same.
  EXPECT_NEAR(sample_at(t, glm::vec2(3.375f, 0.25f)).x, sample_at(t, glm::vec2(0.375f, 0.25f)).x, 1e-5f);
  EXPECT_NEAR(sample_at(t, glm::vec2(-0.625f, 0.25f)).x, sample_at(t, glm::vec2(0.375f, 0.25f)).x, 1e-5f);
}

TEST(Textures, ClampAndNearestFollowTheSampler) {
  Texture tex = ramp();
  tex.repeat_s = false;
  SceneTables t = build_scene_tables(textured_scene(tex, {}));
  // Clamped: u = 0 is pixel 0's value, not the blend with pixel 3.
  EXPECT_NEAR(sample_at(t, glm::vec2(0.0f, 0.25f)).x, 1.0f * k_byte, 1e-5f);
  EXPECT_NEAR(sample_at(t, glm::vec2(7.0f, 0.25f)).x, 31.0f * k_byte, 1e-5f);
  tex = ramp();
  tex.nearest = true;
  t = build_scene_tables(textured_scene(tex, {}));
  EXPECT_NEAR(sample_at(t, glm::vec2(0.49f, 0.25f)).x, 11.0f * k_byte, 1e-6f);
  EXPECT_NEAR(sample_at(t, glm::vec2(0.51f, 0.25f)).x, 21.0f * k_byte, 1e-6f);
}

TEST(Textures, UvTransformIsOffsetRotationScale) {
  // KHR_texture_transform: uv' = T R S uv. Scale 2 then offset 0.25 in u: uv (0.1, 0.25) -> (0.45, 0.25).
  TextureRef r;
  r.scale = glm::vec2(2.0f, 1.0f);
  r.offset = glm::vec2(0.25f, 0.0f);
  SceneTables t = build_scene_tables(textured_scene(ramp(), r));
  const SceneTables plain = build_scene_tables(textured_scene(ramp(), {}));
  EXPECT_NEAR(sample_at(t, glm::vec2(0.1f, 0.25f)).x, sample_at(plain, glm::vec2(0.45f, 0.25f)).x, 1e-5f);
  // Rotation by 90 degrees: R = [cos sin; -sin cos] takes (u, v) to (v, -u).
  r = TextureRef{};
  r.rotation = std::numbers::pi_v<float> / 2.0f;
  t = build_scene_tables(textured_scene(ramp(), r));
  EXPECT_NEAR(sample_at(t, glm::vec2(0.25f, 0.375f)).x, sample_at(plain, glm::vec2(0.375f, -0.25f)).x, 1e-5f);
  EXPECT_NEAR(sample_at(t, glm::vec2(0.25f, 0.375f)).y, sample_at(plain, glm::vec2(0.375f, -0.25f)).y, 1e-5f);
}

TEST(Textures, BaseColourIsDecodedFromSrgbAndMultipliesTheFactor) {
  Texture tex;
  tex.width = tex.height = 1;
  tex.rgba = {188, 0, 255, 255};  // sRGB 188/255 is linear 0.5029
  Scene s = textured_scene(tex, {});
  s.materials[0].albedo = glm::vec3(0.5f, 1.0f, 1.0f);
  const SceneTables t = build_scene_tables(s);
  CpuShadingBinding bind(t);
  const gpu::GpuMaterial m = gpu::textured_material(t.feature_mask, t.materials[0], glm::vec2(0.3f));
  EXPECT_NEAR(m.albedo.x, 0.5f * 0.50289f, 1e-4f);
  EXPECT_EQ(m.albedo.y, 0.0f);
  EXPECT_NEAR(m.albedo.z, 1.0f, 1e-6f);
  // Without the feature bit the kernels never read the texture.
  EXPECT_EQ(gpu::textured_material(0u, t.materials[0], glm::vec2(0.3f)).albedo, glm::vec3(0.5f, 1.0f, 1.0f));
}

TEST(Textures, NormalMapBendsTheShadingNormalInTheTangentFrame) {
  Texture flat;
  flat.width = flat.height = 1;
  // (2 * 255/255 - 1, 2 * 128/255 - 1, 2 * 128/255 - 1) ~ (1, 0, 0): a normal tilted fully along +tangent.
  flat.rgba = {255, 128, 128, 255};
  Scene s = textured_scene(flat, {});
  s.materials[0].base_color_texture = TextureRef{};
  s.materials[0].normal_texture.texture = 0;
  s.tangents = {glm::vec4(1, 0, 0, 1), glm::vec4(1, 0, 0, 1), glm::vec4(1, 0, 0, 1)};
  const SceneTables t = build_scene_tables(s);
  ASSERT_TRUE(t.features.has_normal_maps);
  CpuShadingBinding bind(t);
  const glm::vec3 n = gpu::normal_mapped(t.feature_mask, t.materials[0], glm::vec2(0.5f), glm::vec3(0, 0, 1),
                                         glm::vec4(1, 0, 0, 1));
  const glm::vec3 want = glm::normalize(glm::vec3(1.0f, 2.0f * 128.0f / 255.0f - 1.0f, 2.0f * 128.0f / 255.0f - 1.0f));
  EXPECT_NEAR(glm::length(n - want), 0.0f, 1e-5f);
  // A flat normal map ((128, 128, 255): straight up) leaves the normal as it was.
  Scene up = s;
  up.textures[0].rgba = {128, 128, 255, 255};
  const SceneTables tu = build_scene_tables(up);
  CpuShadingBinding bind_up(tu);
  const glm::vec3 same = gpu::normal_mapped(tu.feature_mask, tu.materials[0], glm::vec2(0.5f), glm::vec3(0, 0, 1),
                                            glm::vec4(1, 0, 0, 1));
  EXPECT_NEAR(same.z, 1.0f, 1e-4f);
}

TEST(Textures, TheBudgetHalvesTheLargestFirst) {
  Texture big;
  big.name = "big";
  big.width = big.height = 256;
  big.rgba.assign(4 * 256 * 256, 200);
  Texture small = big;
  small.name = "small";
  small.width = small.height = 64;
  small.rgba.assign(4 * 64 * 64, 100);
  uint32_t halved = 0;
  // 256 KiB + 16 KiB must fit 100 KiB: halving big once gives 64 KiB + 16 KiB, which fits.
  const std::vector<Texture> fit = fit_texture_budget({big, small}, 100 * 1024, &halved);
  EXPECT_EQ(fit[0].width, 128u);
  EXPECT_EQ(fit[1].width, 64u);
  EXPECT_EQ(halved, 1u);
  EXPECT_EQ(fit[0].rgba[0], 200);  // a box filter keeps a constant image
  // A budget below one pixel a texture still leaves each 1x1.
  const std::vector<Texture> tiny = fit_texture_budget({big, small}, 1, &halved);
  EXPECT_EQ(tiny[0].width, 1u);
  EXPECT_EQ(tiny[1].width, 1u);
  EXPECT_EQ(halved, 2u);
}

TEST(Textures, EmissiveTexturesAreLeftOutOfNextEventEstimation) {
  Texture tex;
  tex.width = tex.height = 1;
  tex.rgba = {255, 255, 255, 255};
  Scene s = textured_scene(tex, {});
  s.materials[0].base_color_texture = TextureRef{};
  s.materials[0].emissive_texture.texture = 0;
  s.materials[0].emission = glm::vec3(2.0f);
  const SceneTables t = build_scene_tables(s);
  // No light in the list (its emission varies over the triangle), but emission is still found.
  EXPECT_NE(t.feature_mask & gpu::k_feature_lights, 0u);
  EXPECT_EQ(t.lights.size(), 1u);
  EXPECT_EQ(t.lights[0].select_pdf, 0.0f);
}

}  // namespace
