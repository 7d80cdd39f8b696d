// gltf_images.h: decoding a glTF image (PNG or JPEG, from a file, a data: URI or a bufferView)
// to 8-bit RGBA, its size checked from the header before any pixel is allocated.
// Internal to src/scene.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "scene/gltf_accessors.h"

namespace icvk {

// The largest texture side and pixel count accepted (a 16384 x 16384 image would need 1 GiB).
constexpr uint32_t k_max_texture_side = 16384;
constexpr uint64_t k_max_texture_pixels = uint64_t{1} << 26;

struct DecodedImage {
  uint32_t width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

// tinygltf's image callback: keeps a URI image's encoded bytes in Image::image for
// decode_gltf_image (a bufferView image's bytes stay in its buffer, checked there).
bool keep_encoded_image(tinygltf::Image* image, int index, std::string* err, std::string* warn, int, int,
                        const unsigned char* bytes, int size, void*);

// Decodes images[index]. A file that could not be read, a bufferView out of range, bytes that are
// no PNG or JPEG, or a size above the limits is an InputError "display: images[i] ...: problem".
DecodedImage decode_gltf_image(const GltfSource& src, int index);

}  // namespace icvk
