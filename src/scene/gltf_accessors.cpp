#include "scene/gltf_accessors.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "scene/scene_loader.h"

namespace icvk {
namespace {

// An accessor with no bufferView is all zeros (or zeros under its sparse values): its count is
// not bounded by any data in the file, so it is bounded here.
constexpr size_t k_max_unbacked_elements = size_t{1} << 24;

std::string index_name(const char* array, int index) { return std::string(array) + "[" + std::to_string(index) + "]"; }

size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;  // INT and DOUBLE are not glTF 2.0 accessor types
  }
}

std::string component_name(int type, bool normalized) {
  const char* n = type == TINYGLTF_COMPONENT_TYPE_BYTE             ? "BYTE"
                  : type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE  ? "UNSIGNED_BYTE"
                  : type == TINYGLTF_COMPONENT_TYPE_SHORT          ? "SHORT"
                  : type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? "UNSIGNED_SHORT"
                  : type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? "UNSIGNED_INT"
                  : type == TINYGLTF_COMPONENT_TYPE_FLOAT          ? "FLOAT"
                                                                   : nullptr;
  if (!n) return "componentType " + std::to_string(type);
  return std::string(normalized ? "normalized " : "") + n;
}

int type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;
  }
}

const char* type_name(int components) {
  static const char* const names[] = {"?", "SCALAR", "VEC2", "VEC3", "VEC4"};
  return names[components >= 1 && components <= 4 ? components : 0];
}

uint32_t float_kind(int type, bool normalized) {
  if (type == TINYGLTF_COMPONENT_TYPE_FLOAT) return k_float;
  if (!normalized) return 0;
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return k_unorm8;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return k_unorm16;
    case TINYGLTF_COMPONENT_TYPE_BYTE: return k_snorm8;
    case TINYGLTF_COMPONENT_TYPE_SHORT: return k_snorm16;
    default: return 0;
  }
}

std::string allowed_list(uint32_t allowed) {
  std::string s;
  const std::pair<uint32_t, const char*> names[] = {{k_float, "FLOAT"},
                                                    {k_unorm8, "normalized UNSIGNED_BYTE"},
                                                    {k_unorm16, "normalized UNSIGNED_SHORT"},
                                                    {k_snorm8, "normalized BYTE"},
                                                    {k_snorm16, "normalized SHORT"}};
  for (const auto& [bit, name] : names) {
    if (allowed & bit) s += (s.empty() ? "" : ", ") + std::string(name);
  }
  return s;
}

// One component, normalized integers mapped as glTF 2.0 §3.11 has it.
double read_component(const uint8_t* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      uint8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? v / 255.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// `count` elements of `element_size` bytes at `offset` in bufferView `view_index`, `stride` bytes
// apart; every byte checked to lie in the view and the view in its buffer.
struct Span {
  const uint8_t* data = nullptr;
  size_t stride = 0;
};

Span checked_span(const GltfSource& src, int view_index, size_t offset, size_t count, size_t element_size,
                  bool strided, const std::string& where) {
  const tinygltf::Model& m = src.model;
  if (view_index < 0 || size_t(view_index) >= m.bufferViews.size()) {
    src.fail(where, "bufferView " + std::to_string(view_index) + " is out of range (the file has " +
                        std::to_string(m.bufferViews.size()) + ")");
  }
  const tinygltf::BufferView& v = m.bufferViews[size_t(view_index)];
  const std::string vwhere = index_name("bufferViews", view_index);
  if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size()) {
    src.fail(vwhere, "buffer " + std::to_string(v.buffer) + " is out of range (the file has " +
                         std::to_string(m.buffers.size()) + ")");
  }
  const std::vector<unsigned char>& data = m.buffers[size_t(v.buffer)].data;
  if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
    src.fail(vwhere, "bytes " + std::to_string(v.byteOffset) + " + " + std::to_string(v.byteLength) +
                         " lie past the end of buffers[" + std::to_string(v.buffer) + "] (" +
                         std::to_string(data.size()) + " bytes)");
  }
  const size_t stride = strided && v.byteStride ? v.byteStride : element_size;
  if (stride < element_size) {
    src.fail(vwhere, "byteStride " + std::to_string(stride) + " is less than the " + std::to_string(element_size) +
                         "-byte elements of " + where);
  }
  Span span{data.data() + v.byteOffset + std::min(offset, v.byteLength), stride};
  if (count == 0) return span;
  // The last element ends at offset + stride * (count - 1) + element_size, computed without overflow.
  const size_t length = v.byteLength;
  if (offset > length || element_size > length - offset || count - 1 > (length - offset - element_size) / stride) {
    src.fail(where, std::to_string(count) + " elements of " + std::to_string(element_size) + " bytes from byteOffset " +
                        std::to_string(offset) + " (stride " + std::to_string(stride) + ") read past the end of " +
                        vwhere + " (" + std::to_string(length) + " bytes)");
  }
  return span;
}

const tinygltf::Accessor& accessor_at(const GltfSource& src, int index, const std::string& where) {
  if (index < 0 || size_t(index) >= src.model.accessors.size()) {
    src.fail(where, "accessor " + std::to_string(index) + " is out of range (the file has " +
                        std::to_string(src.model.accessors.size()) + ")");
  }
  return src.model.accessors[size_t(index)];
}

// Reads every element of accessor `a` (already type-checked) through `put(element, component, value)`.
template <class Put>
void read_elements(const GltfSource& src, const tinygltf::Accessor& a, int components, const std::string& where,
                   Put put) {
  const size_t csize = component_size(a.componentType);
  const size_t esize = csize * size_t(components);
  if (a.bufferView >= 0) {
    const Span s = checked_span(src, a.bufferView, a.byteOffset, a.count, esize, true, where);
    for (size_t e = 0; e < a.count; ++e) {
      for (int c = 0; c < components; ++c) {
        put(e, c, read_component(s.data + e * s.stride + size_t(c) * csize, a.componentType, a.normalized));
      }
    }
  } else if (a.count > k_max_unbacked_elements) {
    src.fail(where, "count " + std::to_string(a.count) + " without a bufferView (at most " +
                        std::to_string(k_max_unbacked_elements) + ")");
  }
  if (!a.sparse.isSparse) return;
  const int n = a.sparse.count;
  if (n < 1 || size_t(n) > a.count) {
    src.fail(where, "sparse.count " + std::to_string(n) + " must be in [1, " + std::to_string(a.count) + "]");
  }
  const int itype = a.sparse.indices.componentType;
  if (itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      itype != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
    src.fail(where, "sparse.indices: " + component_name(itype, false) + " is not an index type");
  }
  if (a.sparse.indices.byteOffset < 0 || a.sparse.values.byteOffset < 0) src.fail(where, "sparse: negative byteOffset");
  const size_t isize = component_size(itype);
  const Span is = checked_span(src, a.sparse.indices.bufferView, size_t(a.sparse.indices.byteOffset), size_t(n), isize,
                               false, where + ".sparse.indices");
  const Span vs = checked_span(src, a.sparse.values.bufferView, size_t(a.sparse.values.byteOffset), size_t(n), esize,
                               false, where + ".sparse.values");
  for (size_t k = 0; k < size_t(n); ++k) {
    const double e = read_component(is.data + k * isize, itype, false);
    if (!(e < double(a.count))) {
      src.fail(where, "sparse index " + std::to_string(uint64_t(e)) + " is not below count " + std::to_string(a.count));
    }
    for (int c = 0; c < components; ++c) {
      put(size_t(e), c, read_component(vs.data + k * esize + size_t(c) * csize, a.componentType, a.normalized));
    }
  }
}

}  // namespace

void GltfSource::fail(const std::string& where, const std::string& problem) const {
  throw InputError(display + ": " + where + ": " + problem);
}

size_t accessor_count(const GltfSource& src, int index, const std::string& where) {
  return accessor_at(src, index, where).count;
}

std::vector<float> read_float_accessor(const GltfSource& src, int index, int components, uint32_t allowed,
                                       const std::string& where) {
  const tinygltf::Accessor& a = accessor_at(src, index, where);
  const std::string aw = where + ": " + index_name("accessors", index);
  if (type_components(a.type) != components) src.fail(aw, std::string("type must be ") + type_name(components));
  if (!(float_kind(a.componentType, a.normalized) & allowed)) {
    src.fail(aw, component_name(a.componentType, a.normalized) + " is not allowed here (allowed: " +
                     allowed_list(allowed) + ")");
  }
  std::vector<float> out;
  // Bounds first (read_elements checks them before reading), then the allocation they bound.
  if (a.bufferView >= 0) {
    checked_span(src, a.bufferView, a.byteOffset, a.count, component_size(a.componentType) * size_t(components), true, aw);
  } else if (a.count > k_max_unbacked_elements) {
    src.fail(aw, "count " + std::to_string(a.count) + " without a bufferView (at most " +
                     std::to_string(k_max_unbacked_elements) + ")");
  }
  out.assign(a.count * size_t(components), 0.0f);
  read_elements(src, a, components, aw, [&](size_t e, int c, double v) { out[e * size_t(components) + size_t(c)] = float(v); });
  for (size_t i = 0; i < out.size(); ++i) {
    if (!std::isfinite(out[i])) {
      src.fail(aw, "element " + std::to_string(i / size_t(components)) + " is not finite");
    }
  }
  return out;
}

std::vector<uint32_t> read_index_accessor(const GltfSource& src, int index, const std::string& where) {
  const tinygltf::Accessor& a = accessor_at(src, index, where);
  const std::string aw = where + ": " + index_name("accessors", index);
  if (a.type != TINYGLTF_TYPE_SCALAR) src.fail(aw, "indices must be SCALAR");
  const int t = a.componentType;
  if (a.normalized || (t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                       t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)) {
    src.fail(aw, "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT, got " + component_name(t, a.normalized));
  }
  if (a.bufferView >= 0) {
    checked_span(src, a.bufferView, a.byteOffset, a.count, component_size(t), true, aw);
  } else if (a.count > k_max_unbacked_elements) {
    src.fail(aw, "count " + std::to_string(a.count) + " without a bufferView (at most " +
                     std::to_string(k_max_unbacked_elements) + ")");
  }
  std::vector<uint32_t> out(a.count, 0);
  read_elements(src, a, 1, aw, [&](size_t e, int, double v) { out[e] = uint32_t(v); });
  return out;
}

}  // namespace icvk
