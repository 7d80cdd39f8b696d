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
//
// The channel naming, exactly: a layer has 1 or 3 channels; a 3-channel layer is "R", "G", "B"
// and a 1-channel layer "Z", prefixed with "<name>." unless the name is "" (so a 1-channel main
// layer is plain "Z"). read_exr splits every channel name at its last '.' and accepts only those
// two sets, so it inverts write_exr exactly; it returns the layers sorted by name ("" first).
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

// Every writer below is atomic: the bytes go to "<path>.tmp-<pid>", which is renamed over `path`
// only once complete, so a failed write leaves the old file (or none), never half a file. A symbolic
// link is followed (the file it names is replaced). Shapes that do not match (data sizes other than
// width*height*channels, channel counts other than 1 or 3, duplicate layer names, reserved or empty
// attribute names, an empty image) are programming errors: std::invalid_argument.

// Writes float (32-bit) channels, ZIP compression. Throws IoError.
void write_exr(const std::filesystem::path& path, const LayeredImage& image);
// Reads every layer and string attribute back (other attributes are not returned). Throws IoError
// for a missing, unreadable, non-EXR or truncated file and for channels outside the naming above.
LayeredImage read_exr(const std::filesystem::path& path);

// Writes rgb (3 floats per pixel, linear radiance) as 8-bit sRGB PNG after multiplying by
// 2^exposure and clamping to [0, 1]. Throws IoError.
// The encoding is the exact piecewise sRGB curve, rounded to the nearest code. NaN is written as 0
// (black), like negative values: the PNG cannot show it, so callers that must catch NaNs check the
// float image (the EXR keeps them).
void write_png(const std::filesystem::path& path, uint32_t width, uint32_t height,
               const std::vector<float>& rgb, float exposure = 0.0f);

// Writes 8-bit RGB bytes (width*height*3, already encoded: a window's pixels) as PNG. Throws IoError.
void write_png8(const std::filesystem::path& path, uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb);

// Throws IoError now if `path` cannot be created or overwritten (missing directory, no permission),
// so a long render fails before it starts rather than at the end. Leaves no file behind: it opens
// an existing file for appending (never truncating) and creates and removes the temporary file a
// write would use, since the write needs the directory to be writable too. A directory is an error.
void check_writable(const std::filesystem::path& path);

}  // namespace icvk
