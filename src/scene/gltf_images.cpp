#include "scene/gltf_images.h"

#include <climits>
#include <cstring>

#include <stb_image.h>

namespace icvk {

bool keep_encoded_image(tinygltf::Image* image, int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  // tinygltf hands a bufferView image over without checking that the view lies in its buffer:
  // those bytes are not touched here (decode_gltf_image reads them after its own checks).
  if (image->bufferView >= 0) return true;
  if (bytes && size > 0) image->image.assign(bytes, bytes + size);
  return true;
}

DecodedImage decode_gltf_image(const GltfSource& src, int index) {
  const tinygltf::Model& m = src.model;
  const tinygltf::Image& image = m.images.at(size_t(index));
  std::string where = "images[" + std::to_string(index) + "]";
  if (!image.uri.empty() && image.uri.rfind("data:", 0) != 0) where += " ('" + image.uri + "')";
  else if (!image.name.empty()) where += " ('" + image.name + "')";

  const unsigned char* bytes = nullptr;
  size_t size = 0;
  if (image.bufferView >= 0) {
    if (size_t(image.bufferView) >= m.bufferViews.size()) {
      src.fail(where, "bufferView " + std::to_string(image.bufferView) + " is out of range");
    }
    const tinygltf::BufferView& v = m.bufferViews[size_t(image.bufferView)];
    if (v.buffer < 0 || size_t(v.buffer) >= m.buffers.size()) src.fail(where, "its bufferView's buffer is out of range");
    const std::vector<unsigned char>& data = m.buffers[size_t(v.buffer)].data;
    if (v.byteOffset > data.size() || v.byteLength > data.size() - v.byteOffset) {
      src.fail(where, "bufferViews[" + std::to_string(image.bufferView) + "] lies past the end of its buffer");
    }
    bytes = data.data() + v.byteOffset;
    size = v.byteLength;
  } else {
    bytes = image.image.data();
    size = image.image.size();
  }
  if (size == 0) {
    src.fail(where, image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "no image data"
                                                                          : "cannot read the image file");
  }
  if (size > size_t(INT_MAX)) src.fail(where, "image data of " + std::to_string(size) + " bytes is too large");

  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, int(size), &w, &h, &channels)) {
    src.fail(where, std::string("cannot decode (") + stbi_failure_reason() + "; PNG and JPEG are supported)");
  }
  if (w < 1 || h < 1 || uint32_t(w) > k_max_texture_side || uint32_t(h) > k_max_texture_side ||
      uint64_t(w) * uint64_t(h) > k_max_texture_pixels) {
    src.fail(where, std::to_string(w) + "x" + std::to_string(h) + " pixels is out of range (at most " +
                        std::to_string(k_max_texture_side) + " a side and " + std::to_string(k_max_texture_pixels) +
                        " pixels)");
  }
  unsigned char* pixels = stbi_load_from_memory(bytes, int(size), &w, &h, &channels, 4);
  if (!pixels) src.fail(where, std::string("cannot decode (") + stbi_failure_reason() + ")");
  DecodedImage out;
  out.width = uint32_t(w);
  out.height = uint32_t(h);
  out.rgba.assign(pixels, pixels + size_t(w) * size_t(h) * 4);
  stbi_image_free(pixels);
  return out;
}

}  // namespace icvk
