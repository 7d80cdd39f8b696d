#include "scene/obj_reader.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string_view>

#include <tiny_obj_loader.h>

#include "scene/scene_loader.h"
#include "scene/triangulate.h"
#include "util/paths.h"

namespace icvk {
namespace {

namespace fs = std::filesystem;

// Statements that define nothing we render (grouping, display attributes, lines and points, and
// the free-form bookkeeping that only matters together with curv/surf): accepted and ignored.
constexpr std::string_view k_ignored[] = {
    "g", "o", "s", "mg", "l", "p", "usemap", "maplib", "lod", "bevel", "c_interp", "d_interp",
    "shadow_obj", "trace_obj", "ctech", "stech", "vp", "cstype", "deg", "bmat", "step", "parm",
    "trim", "hole", "scrv", "sp", "end", "con", "csh"};
// Statements that would define geometry we cannot represent, or pull in another file.
constexpr std::string_view k_unsupported[] = {"curv", "curv2", "surf", "call"};

bool contains(const auto& list, std::string_view word) {
  for (std::string_view w : list) {
    if (w == word) return true;
  }
  return false;
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

class ObjParser {
 public:
  ObjParser(const fs::path& file, const std::string& display) : file_(file), display_(display) {
    mesh_.usemtl_names.push_back("");
    mesh_.usemtl_lines.push_back(0);
  }

  ObjMesh parse(std::string_view text) {
    size_t pos = 0;
    while (pos < text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      ++line_;
      std::string_view line = text.substr(pos, end - pos);
      pos = end + 1;
      if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      statement(line);
    }
    return std::move(mesh_);
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(display_ + ": line " + std::to_string(line_) + ": " + problem);
  }

  void statement(std::string_view line) {
    const std::vector<std::string_view> words = split_words(line);
    if (words.empty()) return;
    const std::string_view key = words[0];
    if (key == "v") {
      // x y z, optionally w (rational curves) or r g b (a common vertex-colour extension).
      if (words.size() != 4 && words.size() != 5 && words.size() != 7) {
        fail("'v' needs x y z (optionally w, or r g b), got " + std::to_string(words.size() - 1) + " numbers");
      }
      vertices_.push_back(vec3(words));
      for (size_t i = 4; i < words.size(); ++i) number(words[i]);
    } else if (key == "vn") {
      if (words.size() != 4) fail("'vn' needs x y z, got " + std::to_string(words.size() - 1) + " numbers");
      normals_.push_back(vec3(words));
    } else if (key == "vt") {
      if (words.size() < 2 || words.size() > 4) {
        fail("'vt' needs 1 to 3 numbers, got " + std::to_string(words.size() - 1));
      }
      for (size_t i = 1; i < words.size(); ++i) number(words[i]);
      ++texcoord_count_;
    } else if (key == "f" || key == "fo") {
      face(words);
    } else if (key == "usemtl") {
      usemtl(trim(line.substr(line.find(key) + key.size())));
    } else if (key == "mtllib") {
      mtllib(trim(line.substr(line.find(key) + key.size())));
    } else if (contains(k_unsupported, key)) {
      fail("'" + std::string(key) + "' is not supported");
    } else if (!contains(k_ignored, key)) {
      fail("unknown statement '" + std::string(key) + "'");
    }
  }

  float number(std::string_view word) const {
    std::string_view digits = word;
    // from_chars rejects a leading '+', which OBJ writers do emit.
    if (digits.size() > 1 && digits[0] == '+') digits.remove_prefix(1);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec == std::errc::result_out_of_range) fail("'" + std::string(word) + "' is out of range");
    if (ec != std::errc() || end != digits.data() + digits.size()) {
      fail("'" + std::string(word) + "' is not a number");
    }
    const float f = static_cast<float>(v);
    if (!std::isfinite(f)) fail("'" + std::string(word) + "' is not a finite number");
    return f;
  }

  glm::vec3 vec3(const std::vector<std::string_view>& words) const {
    return glm::vec3(number(words[1]), number(words[2]), number(words[3]));
  }

  // One index of a face corner: 1-based, or negative counting back from the last one defined.
  uint32_t index(std::string_view word, std::string_view corner, size_t count, const char* what) const {
    long i = 0;
    const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), i);
    if (ec != std::errc() || end != word.data() + word.size()) {
      fail("bad face corner '" + std::string(corner) + "'");
    }
    if (i == 0) fail("face corner '" + std::string(corner) + "': index 0 is invalid (OBJ indices start at 1)");
    const long resolved = i > 0 ? i - 1 : static_cast<long>(count) + i;
    if (resolved < 0 || resolved >= static_cast<long>(count)) {
      fail("face refers to " + std::string(what) + " " + std::to_string(i) + " of " + std::to_string(count));
    }
    return static_cast<uint32_t>(resolved);
  }

  void face(const std::vector<std::string_view>& words) {
    if (words.size() < 4) {
      fail("face has " + std::to_string(words.size() - 1) + " corners, needs at least 3");
    }
    std::vector<glm::vec3> corners, corner_normals;
    bool any_normal = false;
    for (size_t w = 1; w < words.size(); ++w) {
      // v, v/t, v//n or v/t/n
      const std::string_view corner = words[w];
      const size_t s1 = corner.find('/');
      const size_t s2 = s1 == std::string_view::npos ? s1 : corner.find('/', s1 + 1);
      corners.push_back(vertices_[index(corner.substr(0, s1), corner, vertices_.size(), "vertex")]);
      if (s1 != std::string_view::npos) {
        const std::string_view t = corner.substr(s1 + 1, s2 == std::string_view::npos ? s2 : s2 - s1 - 1);
        if (!t.empty()) index(t, corner, texcoord_count_, "texture coordinate");
        if (t.empty() && s2 == std::string_view::npos) fail("bad face corner '" + std::string(corner) + "'");
      }
      glm::vec3 n(0.0f);
      if (s2 != std::string_view::npos) {
        n = normals_[index(corner.substr(s2 + 1), corner, normals_.size(), "normal")];
        any_normal = true;
      }
      corner_normals.push_back(n);
    }
    // From the first face with a normal on, every corner has one ((0, 0, 0) where it has none);
    // the corners before it get zeros now.
    if (any_normal && !has_normals_) {
      mesh_.normals.assign(mesh_.positions.size(), glm::vec3(0.0f));
      has_normals_ = true;
    }
    for (uint32_t c : triangulate_polygon(corners)) {
      mesh_.positions.push_back(corners[c]);
      if (has_normals_) mesh_.normals.push_back(corner_normals[c]);
    }
    const size_t triangles = mesh_.positions.size() / 3 - mesh_.material.size();
    mesh_.material.insert(mesh_.material.end(), triangles, current_material_);
  }

  void usemtl(std::string_view name) {
    if (name.empty()) fail("'usemtl' needs a material name");
    const auto [it, inserted] =
        usemtl_ids_.try_emplace(std::string(name), static_cast<uint32_t>(mesh_.usemtl_names.size()));
    if (inserted) {
      mesh_.usemtl_names.emplace_back(name);
      mesh_.usemtl_lines.push_back(line_);
    }
    current_material_ = it->second;
  }

  // "mtllib a.mtl b.mtl"; a single name with spaces ("mtllib My Model.mtl") is taken whole when
  // such a file exists, since exporters write them unescaped.
  void mtllib(std::string_view rest) {
    if (rest.empty()) fail("'mtllib' needs a file name");
    std::vector<std::string_view> names{rest};
    if (!is_file(file_.parent_path() / rest)) names = split_words(rest);
    for (std::string_view name : names) {
      const fs::path mtl = file_.parent_path() / name;
      std::ifstream in(mtl);
      if (!in || !is_file(mtl)) {
        fail("cannot open material library '" + std::string(name) + "' (resolved to " +
             fs::absolute(mtl).lexically_normal().string() + ")");
      }
      load_mtl(in, (fs::path(display_).parent_path() / name).string());
    }
  }

  void load_mtl(std::istream& file, const std::string& mtl_display) {
    const std::string text{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
    std::istringstream in(text);
    std::map<std::string, int> ids;
    std::vector<tinyobj::material_t> materials;
    std::string warnings, errors;
    tinyobj::LoadMtl(&ids, &materials, &in, &warnings, &errors);
    if (!errors.empty()) throw InputError(mtl_display + ": " + std::string(trim(errors)));
    // The only warning tinyobjloader's MTL reader gives for a usable file is that both `d` and
    // `Tr` set the opacity (we use neither); anything else means a broken file.
    size_t start = 0;
    while (start < warnings.size()) {
      size_t end = warnings.find('\n', start);
      if (end == std::string::npos) end = warnings.size();
      const std::string_view w = trim(std::string_view(warnings).substr(start, end - start));
      if (!w.empty() && w.find("Both `d` and `Tr`") == std::string_view::npos) {
        throw InputError(mtl_display + ": " + std::string(w));
      }
      start = end + 1;
    }
    for (const tinyobj::material_t& m : materials) {
      ObjMaterial material{m.name, glm::vec3(m.diffuse[0], m.diffuse[1], m.diffuse[2]),
                           glm::vec3(m.emission[0], m.emission[1], m.emission[2]), mtl_display};
      bool replaced = false;
      for (ObjMaterial& existing : mesh_.mtl_materials) {
        if (existing.name == material.name) {
          existing = material;
          replaced = true;
        }
      }
      if (!replaced) mesh_.mtl_materials.push_back(std::move(material));
    }
    apply_strict_colors(text, mtl_display);
  }

  // tinyobjloader reads an unparsable number as 0 and "Kd 0.5" as (0.5, 0, 0): the colours we
  // use are read again here, strictly (one value means grey, as the MTL format has it).
  void apply_strict_colors(const std::string& text, const std::string& mtl_display) {
    std::istringstream lines(text);
    std::string line, current;
    for (size_t number_of_line = 1; std::getline(lines, line); ++number_of_line) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
      const std::vector<std::string_view> words = split_words(trim(line));
      if (words.empty()) continue;
      if (words[0] == "newmtl" && words.size() > 1) {
        current = std::string(trim(std::string_view(line).substr(line.find("newmtl") + 6)));
        continue;
      }
      if (words[0] != "Kd" && words[0] != "Ke") continue;
      const std::string where = mtl_display + ": line " + std::to_string(number_of_line) + ": " + std::string(words[0]);
      if (words.size() != 2 && words.size() != 4) throw InputError(where + ": needs 1 or 3 numbers");
      float v[3];
      for (size_t i = 1; i < words.size(); ++i) {
        std::string_view w = words[i];
        if (w.size() > 1 && w[0] == '+') w.remove_prefix(1);
        double d = 0.0;
        const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), d);
        if (ec != std::errc() || end != w.data() + w.size() || !std::isfinite(static_cast<float>(d))) {
          throw InputError(where + ": '" + std::string(words[i]) + "' is not a finite number");
        }
        v[i - 1] = static_cast<float>(d);
      }
      const glm::vec3 color = words.size() == 2 ? glm::vec3(v[0]) : glm::vec3(v[0], v[1], v[2]);
      for (ObjMaterial& m : mesh_.mtl_materials) {
        if (m.name != current || m.mtl_file != mtl_display) continue;
        (words[0] == "Kd" ? m.albedo : m.emission) = color;
      }
    }
  }

  const fs::path& file_;
  const std::string& display_;
  size_t line_ = 0;
  std::vector<glm::vec3> vertices_, normals_;
  bool has_normals_ = false;
  size_t texcoord_count_ = 0;
  std::map<std::string, uint32_t> usemtl_ids_;
  uint32_t current_material_ = 0;
  ObjMesh mesh_;
};

}  // namespace

ObjMesh read_obj(const std::filesystem::path& file, const std::string& display) {
  std::ifstream in(file, std::ios::binary);
  if (!in || !is_file(file)) throw InputError(display + ": cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(display + ": read error");
  return ObjParser(file, display).parse(text);
}

}  // namespace icvk
