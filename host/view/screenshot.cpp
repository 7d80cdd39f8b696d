#include "view/screenshot.h"

#include <stb_image_write.h>

#include <climits>
#include <exception>
#include <stdexcept>
#include <string>

#include "io/atomic_file.h"
#include "io/image_io.h"

namespace icvk::view {
namespace {

// stb calls back from C: exceptions wait here and are rethrown after it returns.
struct Sink {
  AtomicFile* file;
  std::exception_ptr error;
};

void write_to(void* context, void* data, int size) {
  auto* sink = static_cast<Sink*>(context);
  if (sink->error) return;
  try {
    sink->file->write(data, static_cast<size_t>(size));
  } catch (...) {
    sink->error = std::current_exception();
  }
}

}  // namespace

void write_png8(const std::filesystem::path& path, uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb) {
  if (width == 0 || height == 0 || width > INT_MAX / 3 || height > INT_MAX || rgb.size() != size_t{width} * height * 3)
    throw std::invalid_argument(path.string() + ": " + std::to_string(rgb.size()) + " bytes do not make a " +
                                std::to_string(width) + "x" + std::to_string(height) + " RGB image");
  AtomicFile file(path);
  Sink sink{&file, nullptr};
  const int w = static_cast<int>(width), h = static_cast<int>(height);
  const int ok = stbi_write_png_to_func(write_to, &sink, w, h, 3, rgb.data(), w * 3);
  if (sink.error) std::rethrow_exception(sink.error);
  if (!ok) throw_io_error(path, "cannot write: PNG encoding failed");
  file.commit();
}

}  // namespace icvk::view
