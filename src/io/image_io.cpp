// The format-independent parts of image_io.h; the formats are in exr_io.cpp and png_io.cpp.
#include "io/image_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include "io/atomic_file.h"

namespace icvk {

const ImageLayer* LayeredImage::find(const std::string& name) const {
  for (const ImageLayer& layer : layers)
    if (layer.name == name) return &layer;
  return nullptr;
}

// Checks exactly what AtomicFile will need: a regular (or new) target that may be overwritten, and
// a directory in which its temporary file can be created.
void check_writable(const std::filesystem::path& path) {
  const std::filesystem::path target = output_target(path);
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    // Append mode, no O_TRUNC: opening proves we may write without touching the contents.
    const int fd = ::open(target.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (fd < 0) throw_io_error(path, "cannot write", errno);
    ::close(fd);
  }
  const std::filesystem::path probe = temp_path_for(target);
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    // EEXIST: a leftover temporary file of this pid, which the write itself would truncate; it is
    // not ours to remove here.
    if (errno == EEXIST) return;
    throw_io_error(path, "cannot write", errno);
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace icvk
