// image_io.h: writing renders to disk (OpenEXR with AOV layers, tone-mapped PNG) and reading EXR
// back (references, tests).
#pragma once
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace icvk {

// An I/O failure; what() names the file and the problem: "out.png: cannot write: Permission denied".
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One layer of an EXR: "" is the main image (channels R, G, B); others are written as
// "<name>.R/.G/.B" for 3 channels or "<name>.Z" for 1 (e.g. "albedo", "normal", "depth").
// Pixels are row-major from the top-left, `channels` floats per pixel.
struct ImageLayer {
  std::string name;
  uint32_t channels = 3;
  std::vector<float> data;
};

struct LayeredImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<ImageLayer> layers;
  std::map<std::string, std::string> attributes;  // string attributes in the EXR header

  const ImageLayer* find(const std::string& name) const;
};

// Writes float (32-bit) channels, ZIP compression. Throws IoError.
void write_exr(const std::filesystem::path& path, const LayeredImage& image);
// Reads every layer and string attribute back. Throws IoError.
LayeredImage read_exr(const std::filesystem::path& path);

// Writes rgb (3 floats per pixel, linear radiance) as 8-bit sRGB PNG after multiplying by
// 2^exposure and clamping to [0, 1]. Throws IoError.
void write_png(const std::filesystem::path& path, uint32_t width, uint32_t height,
               const std::vector<float>& rgb, float exposure = 0.0f);

// Throws IoError now if `path` cannot be created or overwritten (missing directory, no permission),
// so a long render fails before it starts rather than at the end. Leaves no file behind.
void check_writable(const std::filesystem::path& path);

}  // namespace icvk
