#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "io/image_io.h"

namespace icvk {

void throw_io_error(const std::filesystem::path& path, const std::string& what, int err) {
  std::string message = path.string() + ": " + what;
  if (err != 0) message += std::string(": ") + std::strerror(err);
  throw IoError(message);
}

std::filesystem::path output_target(const std::filesystem::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    // A new file: whether its directory exists and is writable shows when the file is created.
    if (errno == ENOENT) return path;
    throw_io_error(path, "cannot write", errno);
  }
  std::filesystem::path target = path;
  if (S_ISLNK(st.st_mode)) {
    std::error_code ec;
    target = std::filesystem::canonical(path, ec);
    if (ec) throw_io_error(path, "cannot write: cannot follow the symbolic link", ec.value());
    if (::stat(target.c_str(), &st) != 0) throw_io_error(path, "cannot write", errno);
  }
  if (S_ISDIR(st.st_mode)) throw_io_error(path, "cannot write", EISDIR);
  if (!S_ISREG(st.st_mode)) throw_io_error(path, "cannot write: not a regular file");
  return target;
}

std::filesystem::path temp_path_for(const std::filesystem::path& target) {
  std::filesystem::path temp = target;
  temp += ".tmp-" + std::to_string(::getpid());
  return temp;
}

AtomicFile::AtomicFile(const std::filesystem::path& path) : path_(path), target_(output_target(path)) {
  struct stat st {};
  const bool exists = ::stat(target_.c_str(), &st) == 0;
  // The rename would replace a read-only file too; refuse, as overwriting it in place would.
  if (exists && ::access(target_.c_str(), W_OK) != 0) throw_io_error(path_, "cannot write", errno);
  temp_ = temp_path_for(target_);
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int err = errno;
    temp_.clear();  // nothing of ours to remove
    throw_io_error(path_, "cannot write", err);
  }
  // A replaced file keeps its permission bits (best effort: the new file is ours either way).
  if (exists) (void)::fchmod(fd_, st.st_mode & 07777);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!temp_.empty()) ::unlink(temp_.c_str());
}

void AtomicFile::write(const void* data, size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::pwrite(fd_, bytes, size, static_cast<off_t>(pos_));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed_ = true;
      throw_io_error(path_, "cannot write", n < 0 ? errno : ENOSPC);
    }
    bytes += n;
    size -= static_cast<size_t>(n);
    pos_ += static_cast<uint64_t>(n);
  }
}

void AtomicFile::commit() {
  if (failed_) throw_io_error(path_, "cannot write: an earlier write failed");
  // fsync before the rename: after a crash the target is the old file or the whole new one.
  if (::fsync(fd_) != 0) throw_io_error(path_, "cannot write", errno);
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw_io_error(path_, "cannot write", errno);
  if (::rename(temp_.c_str(), target_.c_str()) != 0) throw_io_error(path_, "cannot write", errno);
  temp_.clear();
}

}  // namespace icvk
