// fuzz_support.h: what the libFuzzer harnesses share (docs/reliability.md). Each harness defines
// LLVMFuzzerTestOneInput; under scripts/fuzz.sh it links libFuzzer's main, and in the normal build
// replay_main.cpp replays the committed corpus and regression inputs through it.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string_view>

namespace icvk::fuzz {

// A directory of this process's own (under $TMPDIR, else /tmp), created on first use and removed
// at exit: the parsers under test read files, so each input is written there first.
const std::filesystem::path& scratch_dir();

// Writes `size` bytes to scratch_dir()/name and returns its path.
std::filesystem::path write_scratch(std::string_view name, const uint8_t* data, size_t size);

// A finding: an exception the parser should never let out (anything but its documented user
// error). Prints it and aborts, so libFuzzer saves the input.
[[noreturn]] void unexpected_exception(const char* harness, const char* what);

}  // namespace icvk::fuzz
