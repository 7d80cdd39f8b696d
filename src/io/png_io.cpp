// Tone-mapped PNG output (image_io.h): exposure, clamp, the sRGB transfer function, 8 bits.
#include <stb_image_write.h>

#include <climits>
#include <cmath>
#include <exception>

#include "io/atomic_file.h"
#include "io/image_io.h"

namespace icvk {
namespace {

// The exact piecewise sRGB OETF (IEC 61966-2-1), rounded to the nearest 8-bit code. Computed in
// double so the rounding is the formula's, not float error's. NaN becomes 0 like negatives; callers
// that care about NaNs must look for them in the float image.
uint8_t encode_srgb8(float linear, double scale) {
  double v = static_cast<double>(linear) * scale;
  if (!(v > 0.0)) v = 0.0;  // also NaN
  if (v > 1.0) v = 1.0;
  const double encoded = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return static_cast<uint8_t>(std::lround(encoded * 255.0));
}

// stb hands the encoded file to a C callback: exceptions must not cross it, so they wait here.
struct PngSink {
  AtomicFile* file;
  std::exception_ptr error;
};

void write_to_sink(void* context, void* data, int size) {
  auto* sink = static_cast<PngSink*>(context);
  if (sink->error) return;
  try {
    sink->file->write(data, static_cast<size_t>(size));
  } catch (...) {
    sink->error = std::current_exception();
  }
}

}  // namespace

void write_png(const std::filesystem::path& path, uint32_t width, uint32_t height, const std::vector<float>& rgb,
               float exposure) {
  if (width == 0 || height == 0 || width > INT_MAX / 3 || height > INT_MAX)
    throw std::invalid_argument(path.string() + ": image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is not writable as PNG");
  const size_t count = size_t{width} * height * 3;
  if (rgb.size() != count)
    throw std::invalid_argument(path.string() + ": " + std::to_string(rgb.size()) + " floats, expected " +
                                std::to_string(width) + "*" + std::to_string(height) + "*3 = " + std::to_string(count));
  const double scale = std::exp2(static_cast<double>(exposure));
  std::vector<uint8_t> bytes(count);
  for (size_t i = 0; i < count; ++i) bytes[i] = encode_srgb8(rgb[i], scale);
  write_png8(path, width, height, bytes);
}

void write_png8(const std::filesystem::path& path, uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb) {
  if (width == 0 || height == 0 || width > INT_MAX / 3 || height > INT_MAX || rgb.size() != size_t{width} * height * 3)
    throw std::invalid_argument(path.string() + ": " + std::to_string(rgb.size()) + " bytes do not make a " +
                                std::to_string(width) + "x" + std::to_string(height) + " RGB image");
  AtomicFile file(path);
  PngSink sink{&file, nullptr};
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  const int ok = stbi_write_png_to_func(write_to_sink, &sink, w, h, 3, rgb.data(), w * 3);
  if (sink.error) std::rethrow_exception(sink.error);
  if (!ok) throw_io_error(path, "cannot write: PNG encoding failed");
  file.commit();
}

}  // namespace icvk
