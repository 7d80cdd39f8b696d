#include "scene/gltf_materials.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "scene/gltf_images.h"

namespace icvk {
namespace {

// All textures of one file together: beyond this the scene would not fit a GPU anyway.
constexpr uint64_t k_max_total_texture_pixels = uint64_t{1} << 28;

constexpr double k_inf = std::numeric_limits<double>::infinity();

const tinygltf::Value* member(const tinygltf::Value& object, const char* key) {
  if (!object.IsObject() || !object.Has(key)) return nullptr;
  return &object.Get(key);
}

std::string format(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

std::string interval(double lo, double hi) { return "[" + format(lo) + ", " + format(hi) + "]"; }

double checked(const GltfSource& src, double v, double lo, double hi, const std::string& where) {
  if (!(v >= lo && v <= hi)) src.fail(where, "must be in " + interval(lo, hi) + ", got " + format(v));
  return v;
}

double number(const GltfSource& src, const tinygltf::Value& object, const char* key, double fallback, double lo,
              double hi, const std::string& where) {
  const tinygltf::Value* v = member(object, key);
  if (!v) return fallback;
  if (!v->IsNumber()) src.fail(where + "." + key, "must be a number");
  return checked(src, v->GetNumberAsDouble(), lo, hi, where + "." + key);
}

// A JSON array of `n` numbers in [lo, hi] into out[0..n).
void numbers(const GltfSource& src, const tinygltf::Value& object, const char* key, float* out, size_t n, double lo,
             double hi, const std::string& where) {
  const tinygltf::Value* v = member(object, key);
  if (!v) return;
  if (!v->IsArray() || v->ArrayLen() != n) src.fail(where + "." + key, "must be an array of " + std::to_string(n) + " numbers");
  for (size_t i = 0; i < n; ++i) {
    const tinygltf::Value& e = v->Get(int(i));
    if (!e.IsNumber()) src.fail(where + "." + key, "must be an array of " + std::to_string(n) + " numbers");
    out[i] = float(checked(src, e.GetNumberAsDouble(), lo, hi, where + "." + key));
  }
}

glm::vec3 factor3(const GltfSource& src, const std::vector<double>& v, const std::string& where, size_t n) {
  if (v.size() != n) src.fail(where, "must have " + std::to_string(n) + " numbers, has " + std::to_string(v.size()));
  glm::vec3 r(0.0f);
  for (size_t i = 0; i < n; ++i) {
    const float f = float(checked(src, v[i], 0.0, 1.0, where));
    if (i < 3) r[int(i)] = f;
  }
  return r;
}

bool repeats(const GltfSource& src, int wrap, const std::string& where) {
  if (wrap == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return false;
  // Mirrored repeat is read as repeat (scene.h's Texture).
  if (wrap == TINYGLTF_TEXTURE_WRAP_REPEAT || wrap == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return true;
  src.fail(where, std::to_string(wrap) + " is not a glTF wrap mode (10497, 33071 or 33648)");
}

}  // namespace

void GltfMaterials::warn(const std::string& text) { warnings_.push_back(src_.display + ": " + text); }

uint32_t GltfMaterials::id(int index, const std::string& where) {
  if (index < -1 || index >= int(src_.model.materials.size())) {
    src_.fail(where, "material " + std::to_string(index) + " is out of range (the file has " +
                         std::to_string(src_.model.materials.size()) + ")");
  }
  if (const auto it = ids_.find(index); it != ids_.end()) return it->second;
  Material m = convert(index);
  const uint32_t id = uint32_t(scene_.materials.size());
  scene_.materials.push_back(std::move(m));
  ids_.emplace(index, id);
  return id;
}

Material GltfMaterials::convert(int index) {
  Material m;
  m.type = MaterialType::plastic;
  if (index < 0) {
    // glTF 2.0 §3.9.6: a primitive without a material uses base colour 1, metallic 1, roughness 1.
    m.name = "default";
    m.albedo = glm::vec3(1.0f);
    m.metallic = 1.0f;
    m.roughness = 1.0f;
    return m;
  }
  const tinygltf::Material& g = src_.model.materials[size_t(index)];
  const std::string where = "materials[" + std::to_string(index) + "]";
  m.name = g.name.empty() ? where : g.name;
  const std::string label = "material '" + m.name + "'";
  const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
  const std::string pw = where + ".pbrMetallicRoughness";
  m.albedo = factor3(src_, pbr.baseColorFactor, pw + ".baseColorFactor", 4);
  m.metallic = float(checked(src_, pbr.metallicFactor, 0.0, 1.0, pw + ".metallicFactor"));
  m.roughness = float(checked(src_, pbr.roughnessFactor, 0.0, 1.0, pw + ".roughnessFactor"));
  m.emission = factor3(src_, g.emissiveFactor, where + ".emissiveFactor", 3);

  for (const auto& [name, value] : g.extensions) {
    const std::string ew = where + ".extensions." + name;
    if (name == "KHR_materials_emissive_strength") {
      m.emission *= float(number(src_, value, "emissiveStrength", 1.0, 0.0, 1e30, ew));
    } else if (name == "KHR_materials_specular") {
      m.specular_weight = float(number(src_, value, "specularFactor", 1.0, 0.0, 1.0, ew));
      numbers(src_, value, "specularColorFactor", &m.specular.x, 3, 0.0, 1e30, ew);
      for (const char* t : {"specularTexture", "specularColorTexture"}) {
        if (member(value, t)) warn("ignoring " + name + "." + t + " (" + label + ")");
      }
    } else {
      warn("ignoring unsupported extension " + name + " (" + label + ")");
    }
  }
  if (g.alphaMode == "MASK" || g.alphaMode == "BLEND") {
    warn("alphaMode " + g.alphaMode + " is not supported, rendered opaque (" + label + ")");
  } else if (g.alphaMode != "OPAQUE") {
    src_.fail(where + ".alphaMode", "'" + g.alphaMode + "' is not OPAQUE, MASK or BLEND");
  }

  m.base_color_texture = texture_ref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
                                     pbr.baseColorTexture.extensions, pw + ".baseColorTexture", label);
  m.metallic_roughness_texture =
      texture_ref(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                  pbr.metallicRoughnessTexture.extensions, pw + ".metallicRoughnessTexture", label);
  m.normal_texture = texture_ref(g.normalTexture.index, g.normalTexture.texCoord, g.normalTexture.extensions,
                                 where + ".normalTexture", label);
  if (!std::isfinite(g.normalTexture.scale)) src_.fail(where + ".normalTexture.scale", "must be finite");
  m.normal_texture.strength = float(g.normalTexture.scale);
  m.emissive_texture = texture_ref(g.emissiveTexture.index, g.emissiveTexture.texCoord, g.emissiveTexture.extensions,
                                   where + ".emissiveTexture", label);
  return m;
}

TextureRef GltfMaterials::texture_ref(int texture, int tex_coord, const tinygltf::ExtensionMap& extensions,
                                      const std::string& where, const std::string& material) {
  TextureRef ref;
  if (texture < 0) return ref;
  for (const auto& [name, value] : extensions) {
    if (name != "KHR_texture_transform") {
      warn("ignoring unsupported extension " + name + " (" + material + ", " + where + ")");
      continue;
    }
    const std::string ew = where + ".extensions." + name;
    numbers(src_, value, "offset", &ref.offset.x, 2, -k_inf, k_inf, ew);
    numbers(src_, value, "scale", &ref.scale.x, 2, -k_inf, k_inf, ew);
    ref.rotation = float(number(src_, value, "rotation", 0.0, -1e6, 1e6, ew));
    tex_coord = int(number(src_, value, "texCoord", tex_coord, 0.0, 1e6, ew));
    if (!std::isfinite(ref.offset.x + ref.offset.y + ref.scale.x + ref.scale.y)) src_.fail(ew, "must be finite");
  }
  if (tex_coord != 0) {
    warn(where + ": texCoord " + std::to_string(tex_coord) + " is not supported, TEXCOORD_0 used (" + material + ")");
  }
  ref.texture = scene_texture(texture, where);
  return ref;
}

int32_t GltfMaterials::scene_texture(int texture, const std::string& where) {
  const tinygltf::Model& model = src_.model;
  if (size_t(texture) >= model.textures.size()) {
    src_.fail(where, "texture " + std::to_string(texture) + " is out of range (the file has " +
                         std::to_string(model.textures.size()) + ")");
  }
  const tinygltf::Texture& t = model.textures[size_t(texture)];
  const std::string tw = "textures[" + std::to_string(texture) + "]";
  if (t.source < 0) {
    warn(tw + " has no source image (an extension's image format?): ignored");
    return -1;
  }
  if (size_t(t.source) >= model.images.size()) {
    src_.fail(tw, "source " + std::to_string(t.source) + " is out of range (the file has " +
                      std::to_string(model.images.size()) + " images)");
  }
  tinygltf::Sampler sampler;
  if (t.sampler >= 0) {
    if (size_t(t.sampler) >= model.samplers.size()) {
      src_.fail(tw, "sampler " + std::to_string(t.sampler) + " is out of range (the file has " +
                        std::to_string(model.samplers.size()) + ")");
    }
    sampler = model.samplers[size_t(t.sampler)];
  }
  const std::string sw = "samplers[" + std::to_string(t.sampler) + "]";
  const bool rs = repeats(src_, sampler.wrapS, sw + ".wrapS"), rt = repeats(src_, sampler.wrapT, sw + ".wrapT");
  if (sampler.magFilter != -1 && sampler.magFilter != TINYGLTF_TEXTURE_FILTER_NEAREST &&
      sampler.magFilter != TINYGLTF_TEXTURE_FILTER_LINEAR) {
    src_.fail(sw + ".magFilter", std::to_string(sampler.magFilter) + " is not NEAREST (9728) or LINEAR (9729)");
  }
  const bool nearest = sampler.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
  const auto key = std::make_tuple(t.source, rs, rt, nearest);
  if (const auto it = textures_.find(key); it != textures_.end()) return it->second;

  DecodedImage image = decode_gltf_image(src_, t.source);
  texture_pixels_ += uint64_t(image.width) * image.height;
  if (texture_pixels_ > k_max_total_texture_pixels) {
    src_.fail(tw, "the file's textures exceed " + std::to_string(k_max_total_texture_pixels) + " pixels in all");
  }
  Texture out;
  const tinygltf::Image& source = model.images[size_t(t.source)];
  const bool file = !source.uri.empty() && source.uri.rfind("data:", 0) != 0;
  out.name = file ? (std::filesystem::path(src_.display).parent_path() / source.uri).string() : src_.display + "#images[" + std::to_string(t.source) + "]";
  out.width = image.width;
  out.height = image.height;
  out.rgba = std::move(image.rgba);
  out.repeat_s = rs;
  out.repeat_t = rt;
  out.nearest = nearest;
  const int32_t id = int32_t(scene_.textures.size());
  scene_.textures.push_back(std::move(out));
  textures_.emplace(key, id);
  return id;
}

}  // namespace icvk
