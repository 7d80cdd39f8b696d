// gltf_accessors.h: reading glTF 2.0 accessors (§3.6.2) into plain arrays, every range checked
// against the buffers before anything is allocated: byteOffset, byteStride, count, sparse
// substitution (§3.6.2.3) and the component types each use allows (§3.7.2.1).
// Internal to src/scene.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gltf_model.h"

namespace icvk {

// Where messages come from: "file.gltf: <where>: <problem>", thrown as InputError.
struct GltfSource {
  const tinygltf::Model& model;
  const std::string& display;
  [[noreturn]] void fail(const std::string& where, const std::string& problem) const;
};

// Which component types an attribute may use, as a bit set of the kinds below.
enum GltfComponents : uint32_t {
  k_float = 1u << 0,
  k_unorm8 = 1u << 1,   // unsigned byte, normalized
  k_unorm16 = 1u << 2,  // unsigned short, normalized
  k_snorm8 = 1u << 3,
  k_snorm16 = 1u << 4,
};

// Accessor `index` as `components` floats per element (type SCALAR/VEC2/VEC3/VEC4 for 1 to 4),
// normalized integers mapped to [0, 1] or [-1, 1]. Non-finite floats are an error. `where` names
// the referrer ("meshes[0].primitives[1].attributes.POSITION").
std::vector<float> read_float_accessor(const GltfSource& src, int index, int components, uint32_t allowed,
                                       const std::string& where);

// Accessor `index` as vertex indices (SCALAR, unsigned byte, short or int, not normalized).
std::vector<uint32_t> read_index_accessor(const GltfSource& src, int index, const std::string& where);

// The element count of accessor `index` (checked to exist).
size_t accessor_count(const GltfSource& src, int index, const std::string& where);

}  // namespace icvk
