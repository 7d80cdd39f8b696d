#include "scene/scene_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/gltf_reader.h"
#include "scene/json_reader.h"
#include "scene/media_reader.h"
#include "scene/obj_reader.h"
#include "scene/scene_geometry.h"
#include "scene/scene_materials.h"
#include "util/paths.h"

namespace icvk {
namespace {

namespace fs = std::filesystem;

constexpr float k_infinity = std::numeric_limits<float>::infinity();

// One entry of "meshes" (or the bare OBJ), read but not yet placed: placing needs every MTL
// material known first, since a quad may use a material an OBJ's MTL defines.
struct PendingMesh {
  std::string prefix;  // "scene.json: meshes[1].file: " in front of messages about its file
  std::string obj_display;  // the OBJ as messages name it; empty for inline shapes
  ObjMesh geometry;
  std::optional<fs::path> gltf;  // a glTF file, read when placed (it brings its own materials)
  std::optional<std::string> material;  // overrides every face's material
  std::optional<JsonValue> material_value;  // for "unknown material" messages
  glm::mat4 transform{1.0f};
  bool flip = false;
};

glm::vec3 read_nonzero_vec3(const JsonValue& v) {
  const glm::vec3 r = v.vec3();
  if (r == glm::vec3(0.0f)) v.fail("must not be zero");
  return r;
}

Camera read_camera(const JsonValue& value) {
  const JsonObject c = value.object({"position", "target", "direction", "up", "fov", "resolution"});
  Camera cam;
  cam.position = c.at("position").vec3();
  const std::optional<JsonValue> target = c.find("target"), direction = c.find("direction");
  if (target && direction) c.fail("give 'target' or 'direction', not both");
  if (!target && !direction) c.fail("missing required key 'target' (or 'direction')");
  if (target) {
    const glm::vec3 d = target->vec3() - cam.position;
    if (!(glm::length(d) > 0.0f)) target->fail("must differ from camera.position");
    cam.forward = glm::normalize(d);
  } else {
    cam.forward = glm::normalize(read_nonzero_vec3(*direction));
  }
  const std::optional<JsonValue> up_value = c.find("up");
  const glm::vec3 up = up_value ? read_nonzero_vec3(*up_value) : glm::vec3(0.0f, 1.0f, 0.0f);
  const glm::vec3 side = glm::cross(cam.forward, glm::normalize(up));
  // Below this sine (0.006 degrees) the camera's frame would be mostly rounding.
  if (!(glm::length(side) > 1e-4f)) {
    if (up_value) up_value->fail("is parallel to the view direction");
    c.fail("the default up (0, 1, 0) is parallel to the view direction; give 'up'");
  }
  cam.up = glm::normalize(glm::cross(glm::normalize(side), cam.forward));
  if (const auto fov = c.find("fov")) cam.vertical_fov_deg = fov->number_in(0.0, 180.0, true, true);
  if (const auto res = c.find("resolution")) {
    const std::vector<JsonValue> wh = res->array(2);
    cam.width = wh[0].integer(1, k_max_image_side);
    cam.height = wh[1].integer(1, k_max_image_side);
    const uint64_t pixels = uint64_t(cam.width) * cam.height;
    if (pixels > k_max_image_pixels) {
      res->fail("has " + std::to_string(pixels) + " pixels, at most " + std::to_string(k_max_image_pixels));
    }
  }
  return cam;
}

// The lobe of a material entry with a "type" (docs/materials.md); `m` holds the entry, already
// checked against the type's keys.
Material read_lobe(const JsonObject& m, const JsonValue& type_value) {
  Material lobe;
  const std::string type = type_value.string();
  const auto roughness = [&] {
    if (const auto r = m.find("roughness")) lobe.roughness = r->number_in(0.0, 1.0);
  };
  if (type == "conductor") {
    lobe.type = MaterialType::conductor;
    lobe.specular = glm::vec3(0.9f);
    if (const auto f0 = m.find("f0")) lobe.specular = f0->color(0.0f, 1.0f);
    roughness();
  } else if (type == "plastic") {
    lobe.type = MaterialType::plastic;
    roughness();
    if (const auto v = m.find("metallic")) lobe.metallic = v->number_in(0.0, 1.0);
    if (const auto v = m.find("specular")) lobe.specular_weight = v->number_in(0.0, 1.0);
    // KHR_materials_specular allows any colour >= 0; F0 = 0.04 times it is clamped to 1.
    if (const auto v = m.find("specular_color")) lobe.specular = v->color(0.0f, 25.0f);
  } else if (type == "phong") {
    lobe.type = MaterialType::phong;
    lobe.specular = glm::vec3(0.0f);
    lobe.exponent = 20.0f;
    if (const auto v = m.find("specular")) lobe.specular = v->color(0.0f, 1.0f);
    if (const auto v = m.find("exponent")) lobe.exponent = v->number_in(0.0, 1e6);
  }
  return lobe;
}

std::map<std::string, MaterialOverride> read_materials(const JsonValue& value) {
  std::map<std::string, MaterialOverride> result;
  for (const auto& [name, item] : value.members()) {
    if (name.empty()) item.fail("a material needs a name");
    // Reserved so that scenes written now keep their meaning when the feature arrives.
    if (item.raw().is_object() && item.raw().contains("medium")) {
      JsonValue(item.raw()["medium"], json_child_path(item.path(), "medium"), item.file())
          .fail("not supported yet (reserved for a later issue)");
    }
    // Each type takes its own keys, so a parameter of another lobe is an unknown key.
    std::string type = "diffuse";
    if (item.raw().is_object() && item.raw().contains("type")) {
      const JsonValue t(item.raw()["type"], json_child_path(item.path(), "type"), item.file());
      type = t.string();
      if (type != "diffuse" && type != "conductor" && type != "plastic" && type != "phong") {
        t.fail("unknown material type '" + type + "' (expected diffuse, conductor, plastic or phong)");
      }
    }
    const JsonObject m = type == "conductor" ? item.object({"type", "emission", "f0", "roughness"})
                         : type == "plastic" ? item.object({"type", "albedo", "emission", "roughness", "metallic",
                                                            "specular", "specular_color"})
                         : type == "phong"   ? item.object({"type", "albedo", "emission", "specular", "exponent"})
                                             : item.object({"type", "albedo", "emission"});
    MaterialOverride o;
    if (const auto a = m.find("albedo")) o.albedo = a->color(0.0f, 1.0f);
    if (const auto e = m.find("emission")) o.emission = e->color(0.0f, k_infinity);
    if (const auto t = m.find("type")) {
      o.lobe = read_lobe(m, *t);
      // A conductor has no Lambertian part; its albedo is never read.
      if (type == "conductor") o.albedo = glm::vec3(0.0f);
      if (type == "phong") {
        const glm::vec3 kd = o.albedo.value_or(glm::vec3(0.8f));
        const glm::vec3 total = kd + o.lobe->specular;
        if (total.x > 1.0f || total.y > 1.0f || total.z > 1.0f) {
          item.fail("albedo + specular must be at most 1 in each channel (energy conservation); "
                    "the albedo defaults to 0.8");
        }
      }
    }
    result.emplace(name, o);
  }
  return result;
}

glm::mat4 read_transform(const JsonValue& value) {
  const JsonObject t = value.object({"translate", "rotate", "scale", "matrix"});
  glm::mat4 m(1.0f);
  if (const auto matrix = t.find("matrix")) {
    if (t.has("translate") || t.has("rotate") || t.has("scale")) {
      t.fail("'matrix' cannot be combined with 'translate', 'rotate' or 'scale'");
    }
    const std::vector<JsonValue> rows = matrix->array(4);
    for (int r = 0; r < 4; ++r) {
      const std::vector<JsonValue> row = rows[size_t(r)].array(4);
      for (int col = 0; col < 4; ++col) m[col][r] = static_cast<float>(row[size_t(col)].number());
    }
    if (m[0][3] != 0.0f || m[1][3] != 0.0f || m[2][3] != 0.0f || m[3][3] != 1.0f) rows[3].fail("must be [0, 0, 0, 1] (affine only)");
    const float det = glm::determinant(glm::mat3(m));
    if (!(std::fabs(det) > 0.0f) || !std::isfinite(det)) matrix->fail("is singular");
    return m;
  }
  // p' = translate(rotate(scale(p))): the usual order, so "scale" means in the mesh's own frame.
  if (const auto tr = t.find("translate")) m = glm::translate(m, tr->vec3());
  if (const auto rot = t.find("rotate")) {
    const JsonObject r = rot->object({"axis", "degrees"});
    const glm::vec3 axis = glm::normalize(read_nonzero_vec3(r.at("axis")));
    m = glm::rotate(m, glm::radians(static_cast<float>(r.at("degrees").number())), axis);
  }
  if (const auto sc = t.find("scale")) {
    const glm::vec3 s = sc->raw().is_number() ? glm::vec3(static_cast<float>(sc->number())) : sc->vec3();
    if (s.x == 0.0f || s.y == 0.0f || s.z == 0.0f) sc->fail("must not be zero in any axis");
    m = glm::scale(m, s);
  }
  return m;
}

ObjMesh inline_mesh(std::vector<glm::vec3> positions) {
  ObjMesh mesh;
  mesh.material.assign(positions.size() / 3, 0);
  mesh.positions = std::move(positions);
  mesh.usemtl_names = {""};
  mesh.usemtl_lines = {0};
  return mesh;
}

PendingMesh read_mesh(const JsonValue& value, const fs::path& json_dir, const std::string& display) {
  if (!value.raw().is_object()) value.object({});  // the type error
  const std::string type = value.raw().contains("type") ? JsonObject(value).at("type").string() : "obj";
  const int kind = type == "obj" ? 0 : type == "quad" ? 1 : type == "box" ? 2 : type == "gltf" ? 3 : -1;
  if (kind < 0) JsonObject(value).at("type").fail("must be \"obj\", \"quad\", \"box\" or \"gltf\", got \"" + type + "\"");
  const JsonObject o = kind == 0   ? value.object({"type", "file", "transform", "material", "flip"})
                       : kind == 1 ? value.object({"type", "corners", "transform", "material", "flip"})
                       : kind == 2 ? value.object({"type", "min", "max", "inward", "transform", "material"})
                                   : value.object({"type", "file", "transform"});

  // The cheap checks first, so a typo in the entry is reported before its OBJ is read.
  PendingMesh mesh;
  mesh.prefix = display + ": " + value.path() + ": ";
  if (const auto t = o.find("transform")) mesh.transform = read_transform(*t);
  if (const auto f = o.find("flip")) mesh.flip = f->boolean();
  if (const auto m = o.find("material")) {
    mesh.material = m->string();
    mesh.material_value = *m;
  }
  if (kind == 0 || kind == 3) {
    const JsonValue file = o.at("file");
    const std::string name = file.string();
    const fs::path resolved = json_dir / name;
    if (name.empty()) file.fail("empty file name");
    if (!is_file(resolved)) {
      file.fail("cannot open '" + name + "' (resolved to " + fs::absolute(resolved).lexically_normal().string() + ")");
    }
    mesh.prefix = display + ": " + file.path() + ": ";
    mesh.obj_display = (fs::path(display).parent_path() / name).string();
    if (kind == 3) {
      mesh.gltf = resolved;
      return mesh;
    }
    try {
      mesh.geometry = read_obj(resolved, mesh.obj_display);
    } catch (const InputError& e) {
      throw InputError(mesh.prefix + e.what());
    }
  } else if (kind == 1) {
    const std::vector<JsonValue> c = o.at("corners").array(4);
    const glm::vec3 corners[4] = {c[0].vec3(), c[1].vec3(), c[2].vec3(), c[3].vec3()};
    mesh.geometry = inline_mesh(quad_triangles(corners));
  } else {
    const JsonValue max_value = o.at("max");
    const glm::vec3 lo = o.at("min").vec3(), hi = max_value.vec3();
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) max_value.fail("must exceed 'min' in every axis");
    const auto inward = o.find("inward");
    mesh.geometry = inline_mesh(box_triangles(lo, hi, inward && inward->boolean()));
  }
  return mesh;
}

RenderSettings read_render(const JsonValue& value) {
  const JsonObject r = value.object({"spp", "max_depth", "rr_start_depth", "seed"});
  RenderSettings s;
  if (const auto v = r.find("spp")) s.spp = v->integer(1, 1000000);
  if (const auto v = r.find("max_depth")) s.max_depth = v->integer(1, 64);
  if (const auto v = r.find("rr_start_depth")) s.rr_start_depth = v->integer(1, 64);
  if (const auto v = r.find("seed")) s.seed = v->integer(0, std::numeric_limits<uint32_t>::max());
  return s;
}

// Resolves materials and appends every mesh to the scene.
void place_meshes(Scene& scene, std::vector<PendingMesh>& meshes, MaterialTable& table, bool from_json) {
  for (const PendingMesh& m : meshes) table.add_mtl(m.geometry.mtl_materials, m.prefix);
  GeometryBuilder builder(scene);
  for (PendingMesh& m : meshes) {
    if (m.gltf) {
      try {
        append_gltf(scene, builder, *m.gltf, m.obj_display, m.transform);
      } catch (const InputError& e) {
        throw InputError(m.prefix + e.what());
      }
      continue;
    }
    const ObjMesh& g = m.geometry;
    std::vector<bool> used(g.usemtl_names.size(), false);
    for (uint32_t slot : g.material) used[slot] = true;
    std::vector<uint32_t> slot_ids(g.usemtl_names.size(), 0);
    if (m.material) {
      if (!table.defines(*m.material)) m.material_value->fail("unknown material '" + *m.material + "'");
      std::fill(slot_ids.begin(), slot_ids.end(), table.id(*m.material));
    } else {
      for (size_t slot = 0; slot < slot_ids.size(); ++slot) {
        if (!used[slot]) continue;
        const std::string& name = slot == 0 ? std::string("default") : g.usemtl_names[slot];
        if (!table.defines(name)) {
          throw InputError(m.prefix + m.obj_display + ": line " + std::to_string(g.usemtl_lines[slot]) +
                           ": usemtl '" + name + "': no such material in its MTL files" +
                           (from_json ? " or the scene's \"materials\"" : ""));
        }
        slot_ids[slot] = table.id(name);
      }
    }
    std::vector<uint32_t> ids(g.material.size());
    for (size_t t = 0; t < ids.size(); ++t) ids[t] = slot_ids[g.material[t]];
    const std::string where = m.prefix.empty() ? m.obj_display : m.prefix.substr(0, m.prefix.size() - 2);
    builder.append(g.positions, g.normals, ids, m.transform, m.flip, where);
    m.geometry = ObjMesh();  // free it as we go: a big scene need not be held twice
  }
  builder.finish();
}

// A scene without light is accepted: it renders black (issue #5's hard cases need one, and the
// renderers handle an empty light table). A scene without triangles has nothing to build a BVH of.
void check_result(const Scene& scene, const std::string& display) {
  if (scene.triangle_count() == 0) {
    throw InputError(display + ": no triangles" +
                     (scene.dropped_degenerate ? " (all " + std::to_string(scene.dropped_degenerate) +
                                                     " were degenerate)"
                                               : std::string()));
  }
}

Scene load_json_scene(const fs::path& path, const std::string& display) {
  const nlohmann::json doc = parse_json_file(path, display);
  const JsonValue root(doc, "", display);
  const JsonObject top = root.object({"description", "camera", "meshes", "materials", "sky", "media", "render"});
  if (const auto d = top.find("description")) d->string();

  Scene scene;
  scene.name = path.stem().string();
  scene.source = path;
  std::optional<Camera> camera;
  if (const auto c = top.find("camera")) camera = read_camera(*c);
  std::map<std::string, MaterialOverride> overrides;
  if (const auto m = top.find("materials")) overrides = read_materials(*m);
  if (const auto s = top.find("sky")) {
    scene.sky_radiance = s->object({"radiance"}).at("radiance").color(0.0f, k_infinity);
  }
  if (const auto m = top.find("media")) scene.media = read_media(*m, path.parent_path());
  if (const auto r = top.find("render")) scene.settings = read_render(*r);
  std::vector<PendingMesh> meshes;
  for (const JsonValue& m : top.at("meshes").array()) meshes.push_back(read_mesh(m, path.parent_path(), display));

  MaterialTable table(scene, std::move(overrides));
  place_meshes(scene, meshes, table, true);
  check_result(scene, display);
  // The scene's camera, else the first a glTF mesh brings, else one framing the scene.
  if (!camera && !scene.cameras.empty()) camera = scene.cameras[0];
  scene.camera = camera ? *camera : framed_camera(scene, 512, 512);
  scene.camera_framed = !camera;
  return scene;
}

Scene load_gltf_scene(const fs::path& path, const std::string& display) {
  Scene scene;
  scene.name = path.stem().string();
  scene.source = path;
  GeometryBuilder builder(scene);
  append_gltf(scene, builder, path, display, glm::mat4(1.0f));
  builder.finish();
  check_result(scene, display);
  scene.camera_framed = scene.cameras.empty();
  scene.camera = scene.camera_framed ? framed_camera(scene, 512, 512) : scene.cameras[0];
  return scene;
}

Scene load_obj_scene(const fs::path& path, const std::string& display) {
  Scene scene;
  scene.name = path.stem().string();
  scene.source = path;
  std::vector<PendingMesh> meshes(1);
  meshes[0].obj_display = display;
  meshes[0].geometry = read_obj(path, display);
  MaterialTable table(scene, {});
  place_meshes(scene, meshes, table, false);
  check_result(scene, display);
  scene.camera = framed_camera(scene, 512, 512);
  scene.camera_framed = true;
  return scene;
}

}  // namespace

Camera framed_camera(const Scene& scene, uint32_t width, uint32_t height) {
  glm::vec3 lo(k_infinity), hi(-k_infinity);
  for (const glm::vec3& p : scene.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return frame_camera(lo, hi, width, height);
}

Camera frame_camera(glm::vec3 lo, glm::vec3 hi, uint32_t width, uint32_t height) {
  Camera cam;
  cam.vertical_fov_deg = 45.0f;
  cam.width = width;
  cam.height = height;
  const glm::vec3 centre = 0.5f * (lo + hi);
  float radius = 0.5f * glm::length(hi - lo);
  if (!(radius > 0.0f) || !std::isfinite(radius)) radius = 1.0f;
  // The bounding sphere fits the narrower of the two fields of view.
  const float half_v = glm::radians(0.5f * cam.vertical_fov_deg);
  const float aspect = float(width) / float(std::max(height, 1u));
  const float half = std::min(half_v, std::atan(std::tan(half_v) * aspect));
  cam.position = centre + glm::vec3(0.0f, 0.0f, radius / std::sin(half));
  cam.forward = glm::vec3(0.0f, 0.0f, -1.0f);
  cam.up = glm::vec3(0.0f, 1.0f, 0.0f);
  return cam;
}

Scene load_scene(const std::filesystem::path& path) {
  const std::string display = path.string();
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".json" && ext != ".obj" && ext != ".gltf" && ext != ".glb") {
    throw InputError(display + ": unsupported scene file type '" + path.extension().string() +
                     "' (expected .json, .obj, .gltf or .glb)");
  }
  if (!is_file(path)) throw InputError(display + ": cannot open (no such file)");
  if (ext == ".gltf" || ext == ".glb") return load_gltf_scene(path, display);
  return ext == ".json" ? load_json_scene(path, display) : load_obj_scene(path, display);
}

void select_camera(Scene& scene, uint32_t index) {
  const size_t n = scene.cameras.size();
  if (n == 0) throw InputError(scene.source.string() + ": camera " + std::to_string(index) + ": the scene defines no cameras");
  if (index >= n) {
    throw InputError(scene.source.string() + ": camera " + std::to_string(index) + " is out of range (the scene defines " +
                     std::to_string(n) + (n == 1 ? " camera: 0)" : " cameras: 0 to " + std::to_string(n - 1) + ")"));
  }
  scene.camera = scene.cameras[index];
  scene.camera_framed = false;
}

}  // namespace icvk
