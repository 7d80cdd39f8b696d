// atomic_file.h: writing an output file so that it appears complete or not at all. The bytes go to
// "<path>.tmp-<pid>" in the target's directory and commit() renames that over the target, so an
// exception, a full disk or a Ctrl-C'd render never leaves a half-written image under the real
// name. (Only a second Ctrl-C, which exits without unwinding, can leave the temporary file.)
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace icvk {

// Throws IoError("PATH: WHAT") or, with an errno value, IoError("PATH: WHAT: strerror(err)").
[[noreturn]] void throw_io_error(const std::filesystem::path& path, const std::string& what, int err = 0);

// The file a write to `path` really replaces: `path` itself, or what it links to when it is a
// symbolic link (renaming over the link would replace the link, not the file). Throws IoError when
// `path` is a directory or another non-regular file, or when it cannot be inspected.
std::filesystem::path output_target(const std::filesystem::path& path);

// The temporary name a write to `target` uses: "<target>.tmp-<pid>".
std::filesystem::path temp_path_for(const std::filesystem::path& target);

class AtomicFile {
 public:
  // Creates the temporary file. Errors name `path`, the name the caller asked for.
  explicit AtomicFile(const std::filesystem::path& path);
  ~AtomicFile();  // removes the temporary file unless commit() succeeded
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Writes at the current position and advances it. Throws IoError; after a failure the file can no
  // longer be committed, even if the caller swallowed the exception (OpenEXR's destructors do).
  void write(const void* data, size_t size);
  void seek(uint64_t offset) { pos_ = offset; }
  uint64_t tell() const { return pos_; }

  // Flushes to disk and renames the temporary file over the target. Throws IoError.
  void commit();

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, target_, temp_;
  int fd_ = -1;
  uint64_t pos_ = 0;
  bool failed_ = false;
};

}  // namespace icvk
