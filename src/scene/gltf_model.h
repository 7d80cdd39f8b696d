// gltf_model.h: tinygltf as src/scene uses it. Internal to src/scene (it exposes tinygltf's and
// nlohmann::json's types, which icvk_core links privately).
//
// tinygltf reads the JSON, the buffers and the image files; it decodes nothing: images are
// decoded by gltf_images.cpp (stb_image, with size limits checked before any pixel is allocated),
// and the file system goes through gltf_reader.cpp's callbacks (no path expansion, no search of
// the working directory).
#pragma once

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>
