// obj_reader.h: a strict Wavefront OBJ reader (materials from MTL through tinyobjloader).
//
// The OBJ itself is parsed here rather than by tinyobjloader, because tinyobjloader 2.0rc10 turns
// unparsable numbers and "nan" into 0, ignores unknown statements, skips faces with out-of-range
// indices with only a warning (naming the last line of the file), and forgets the name of a
// `usemtl` it finds in no MTL file. Every one of those is an error here, with its line number.
// The MTL files are small and lenient by nature; tinyobjloader reads them.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace icvk {

struct ObjMaterial {
  std::string name;
  glm::vec3 albedo{0.0f};    // Kd
  glm::vec3 emission{0.0f};  // Ke
  std::string mtl_file;      // where it was defined, for messages
};

// A triangulated OBJ, in the file's own coordinates and winding.
struct ObjMesh {
  std::vector<glm::vec3> positions;  // 3 per triangle
  // Empty if no face refers to a normal; else 3 per triangle, (0, 0, 0) where a corner has none.
  std::vector<glm::vec3> normals;
  std::vector<uint32_t> material;    // 1 per triangle, an index into usemtl_names
  // The names given to `usemtl`; entry 0 is "" for faces before any usemtl.
  std::vector<std::string> usemtl_names;
  std::vector<size_t> usemtl_lines;  // the first line naming each, for messages
  std::vector<ObjMaterial> mtl_materials;  // everything its MTL files define (last one wins)
};

// Reads `file`; `display` is how messages name it. Throws InputError "display: line N: problem"
// for malformed statements, indices out of range, non-finite numbers and missing MTL files.
ObjMesh read_obj(const std::filesystem::path& file, const std::string& display);

}  // namespace icvk
