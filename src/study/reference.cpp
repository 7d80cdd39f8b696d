#include "study/reference.h"

#include <cstdio>
#include <sstream>

#include "render/frame_setup.h"
#include "util/hash.h"
#include "util/version.h"

namespace icvk {

uint64_t scene_render_key(const Scene& scene, const RenderOptions& o) {
  // The scene's content, then what the image adds: the camera for this size, the path depths and
  // how camera rays cross the pixel. Seed and method stay out (the seed is stated separately; the
  // method is how the light is estimated, not which light).
  const gpu::FrameUniforms camera = camera_uniforms(scene, o.width, o.height);
  uint64_t h = fnv1a(&camera, sizeof camera, scene_content_hash(scene));
  for (uint32_t v : {o.width, o.height, o.max_depth, o.rr_start_depth, o.pixel_centres ? 1u : 0u}) h = hash_u32(v, h);
  return h;
}

std::string hex_key(uint64_t key) {
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(key));
  return text;
}

LayeredImage reference_to_exr(const ReferenceImage& ref) {
  LayeredImage im;
  im.width = ref.width;
  im.height = ref.height;
  im.layers = {{"", 3, ref.color},
               {"direct", 3, ref.direct},
               {"indirect", 3, ref.indirect},
               {"variance", 3, ref.color_variance},
               {"indirect_variance", 3, ref.indirect_variance}};
  if (!ref.volume.empty()) im.layers.push_back({"volume", 3, ref.volume});
  auto& a = im.attributes;
  a["icvk.version"] = version();
  a["icvk.reference.key"] = ref.key;
  a["icvk.reference.spp"] = std::to_string(ref.spp);
  a["icvk.reference.seed"] = std::to_string(ref.seed);
  std::ostringstream e;
  e.precision(17);
  e << ref.rel_std_error;
  a["icvk.reference.rel_std_error"] = e.str();
  a["icvk.reference.max_depth"] = std::to_string(ref.max_depth);
  a["icvk.reference.rr_start_depth"] = std::to_string(ref.rr_start_depth);
  a["icvk.reference.scene"] = ref.scene;
  a["icvk.reference.wall_ms"] = std::to_string(ref.wall_ms);
  a["icvk.reference.pixels"] = ref.pixel_centres ? "centres" : "jittered";
  a["icvk.method"] = "pt";
  return im;
}

namespace {

const std::string& attribute(const LayeredImage& im, const std::string& name, const std::filesystem::path& path) {
  const auto it = im.attributes.find(name);
  if (it == im.attributes.end())
    throw IoError(path.string() + ": not an icvk reference (no '" + name + "' in its header; make one with icvk reference)");
  return it->second;
}

template <class T>
T number(const LayeredImage& im, const std::string& name, const std::filesystem::path& path) {
  const std::string& text = attribute(im, name, path);
  std::istringstream in(text);
  T v{};
  if (!(in >> v) || !in.eof()) throw IoError(path.string() + ": header '" + name + "' is not a number: '" + text + "'");
  return v;
}

std::vector<float> layer(const LayeredImage& im, const std::string& name, const std::filesystem::path& path) {
  const ImageLayer* l = im.find(name);
  if (!l || l->channels != 3)
    throw IoError(path.string() + ": not an icvk reference (no RGB layer '" + (name.empty() ? "RGB" : name) + "')");
  return l->data;
}

}  // namespace

ReferenceImage reference_from_exr(const LayeredImage& im, const std::filesystem::path& path) {
  ReferenceImage r;
  r.key = attribute(im, "icvk.reference.key", path);
  r.width = im.width;
  r.height = im.height;
  r.color = layer(im, "", path);
  r.direct = layer(im, "direct", path);
  r.indirect = layer(im, "indirect", path);
  r.color_variance = layer(im, "variance", path);
  r.indirect_variance = layer(im, "indirect_variance", path);
  if (im.find("volume")) r.volume = layer(im, "volume", path);
  r.spp = number<uint32_t>(im, "icvk.reference.spp", path);
  r.seed = number<uint32_t>(im, "icvk.reference.seed", path);
  r.rel_std_error = number<double>(im, "icvk.reference.rel_std_error", path);
  r.max_depth = number<uint32_t>(im, "icvk.reference.max_depth", path);
  r.rr_start_depth = number<uint32_t>(im, "icvk.reference.rr_start_depth", path);
  r.wall_ms = number<double>(im, "icvk.reference.wall_ms", path);
  r.scene = attribute(im, "icvk.reference.scene", path);
  r.pixel_centres = attribute(im, "icvk.reference.pixels", path) == "centres";
  return r;
}

bool reference_fits(const ReferenceImage& ref, const std::string& key, const ReferenceSettings& s, std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  if (ref.key != key) return fail("it was made for another scene, camera, size or depth (key " + ref.key + ", wanted " + key + ")");
  if (s.spp) {
    if (ref.spp < *s.spp) return fail("it has " + std::to_string(ref.spp) + " spp, " + std::to_string(*s.spp) + " asked");
  } else if (ref.rel_std_error > s.rel_error * 1.0001 && ref.spp < s.max_spp) {
    return fail("its relative error " + std::to_string(ref.rel_std_error) + " is above the " +
                std::to_string(s.rel_error) + " asked");
  }
  return true;
}

}  // namespace icvk
