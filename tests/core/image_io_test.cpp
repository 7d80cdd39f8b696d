// Image output and input (src/io/image_io.h): EXR round trips bit-exact with layers and string
// attributes, PNG carries the exact sRGB encoding, errors name the file, and writes are atomic (a
// failed write leaves the old file and no temporary files; check_writable destroys nothing).
#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <iterator>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/image_io.h"

namespace {

namespace fs = std::filesystem;
using icvk::ImageLayer;
using icvk::IoError;
using icvk::LayeredImage;

// A fresh directory per test, removed afterwards (permissions restored first).
class ImageIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("icvk-image-io-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }

  // Every entry in the directory: atomic writes must leave nothing but their targets.
  std::set<std::string> entries() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.insert(e.path().filename().string());
    return names;
  }

  fs::path dir_;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

// A message must name the file and say what went wrong.
template <typename F>
std::string io_error_of(F&& f) {
  try {
    f();
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no IoError";
  return {};
}

std::vector<float> random_floats(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(-10.0f, 10.0f);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

LayeredImage layered(uint32_t w, uint32_t h) {
  LayeredImage image;
  image.width = w;
  image.height = h;
  const size_t n = size_t{w} * h;
  image.layers = {{"", 3, random_floats(n * 3, 1)},
                  {"albedo", 3, random_floats(n * 3, 2)},
                  {"depth", 1, random_floats(n, 3)},
                  {"normal", 3, random_floats(n * 3, 4)}};
  // Values a lossy path would change: NaN with a payload, infinities, -0, a denormal, the extremes.
  const float specials[] = {std::bit_cast<float>(0x7fc12345u), std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(), -0.0f, std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()};
  std::vector<float>& rgb = image.layers[0].data;
  for (size_t i = 0; i < std::size(specials) && i < rgb.size(); ++i) rgb[i] = specials[i];
  image.attributes = {{"icvk.scene", "scenes/cornell.json"}, {"icvk.spp", "128"}, {"empty", ""},
                      {"comments", "unicode: \xc3\xa9 and spaces"}};
  return image;
}

void expect_bits_equal(const std::vector<float>& a, const std::vector<float>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(std::bit_cast<uint32_t>(a[i]), std::bit_cast<uint32_t>(b[i])) << what << " float " << i;
}

void expect_same(const LayeredImage& written, const LayeredImage& read) {
  EXPECT_EQ(read.width, written.width);
  EXPECT_EQ(read.height, written.height);
  EXPECT_EQ(read.attributes, written.attributes);
  ASSERT_EQ(read.layers.size(), written.layers.size());
  for (const ImageLayer& layer : written.layers) {
    const ImageLayer* back = read.find(layer.name);
    ASSERT_NE(back, nullptr) << "layer '" << layer.name << "'";
    EXPECT_EQ(back->channels, layer.channels) << layer.name;
    expect_bits_equal(layer.data, back->data, "layer '" + layer.name + "'");
  }
}

TEST_F(ImageIo, ExrRoundTripIsBitExactWithLayersAndAttributes) {
  for (auto [w, h] : {std::pair{7u, 3u}, std::pair{1u, 1u}, std::pair{33u, 17u}}) {
    const LayeredImage image = layered(w, h);
    const fs::path path = dir_ / "out.exr";
    icvk::write_exr(path, image);
    const LayeredImage back = icvk::read_exr(path);
    expect_same(image, back);
    // Sorted by name, the main layer first.
    ASSERT_EQ(back.layers.size(), 4u);
    EXPECT_EQ(back.layers[0].name, "");
    EXPECT_EQ(back.layers[1].name, "albedo");
    EXPECT_EQ(back.layers[2].name, "depth");
    EXPECT_EQ(back.layers[3].name, "normal");
  }
  EXPECT_EQ(entries(), std::set<std::string>{"out.exr"});
}

TEST_F(ImageIo, ExrOneChannelMainLayerAndDottedNamesRoundTrip) {
  LayeredImage image;
  image.width = 5;
  image.height = 2;
  image.layers = {{"", 1, random_floats(10, 5)},
                  {"aov.diffuse", 3, random_floats(30, 6)},
                  {"aov.diffuse.variance", 1, random_floats(10, 7)}};
  const fs::path path = dir_ / "single.exr";
  icvk::write_exr(path, image);
  expect_same(image, icvk::read_exr(path));
}

TEST_F(ImageIo, ExrShapeMistakesAreInvalidArgumentAndWriteNothing) {
  const fs::path path = dir_ / "bad.exr";
  LayeredImage image = layered(7, 3);
  image.layers[1].data.pop_back();
  EXPECT_THROW(icvk::write_exr(path, image), std::invalid_argument);

  image = layered(7, 3);
  image.layers[2].channels = 2;
  EXPECT_THROW(icvk::write_exr(path, image), std::invalid_argument);

  image = layered(7, 3);
  image.layers.push_back(image.layers[1]);
  EXPECT_THROW(icvk::write_exr(path, image), std::invalid_argument);

  image = layered(7, 3);
  image.attributes["compression"] = "none";  // a standard attribute of another type
  EXPECT_THROW(icvk::write_exr(path, image), std::invalid_argument);

  image = layered(7, 3);
  image.width = 0;
  EXPECT_THROW(icvk::write_exr(path, image), std::invalid_argument);
  EXPECT_TRUE(entries().empty());
}

TEST_F(ImageIo, ReadingMissingNonExrOrTruncatedFilesNamesTheFile) {
  const fs::path missing = dir_ / "missing.exr";
  std::string message = io_error_of([&] { icvk::read_exr(missing); });
  EXPECT_NE(message.find(missing.string()), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;

  const fs::path text = dir_ / "text.exr";
  write_text(text, "this is not an image\n");
  message = io_error_of([&] { icvk::read_exr(text); });
  EXPECT_NE(message.find(text.string() + ": not an OpenEXR file"), std::string::npos) << message;

  const fs::path empty = dir_ / "empty.exr";
  write_text(empty, "");
  message = io_error_of([&] { icvk::read_exr(empty); });
  EXPECT_NE(message.find(empty.string() + ": not an OpenEXR file"), std::string::npos) << message;

  // Random data compresses badly, so the pixel chunks are most of the file.
  const fs::path full = dir_ / "full.exr";
  icvk::write_exr(full, layered(64, 64));
  const auto size = fs::file_size(full);
  for (const auto keep : {size - 1, size / 2, uintmax_t{300}, uintmax_t{8}}) {
    const fs::path cut = dir_ / "cut.exr";
    fs::copy_file(full, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, keep);
    message = io_error_of([&] { icvk::read_exr(cut); });
    EXPECT_EQ(message.rfind(cut.string() + ": cannot read EXR: ", 0), 0u) << "kept " << keep << " bytes: " << message;
  }

  const fs::path directory = dir_ / "sub.exr";
  fs::create_directory(directory);
  message = io_error_of([&] { icvk::read_exr(directory); });
  EXPECT_EQ(message.rfind(directory.string() + ": ", 0), 0u) << message;
}

// The reference formula, in double: linear → sRGB code.
int srgb_code(double v) {
  v = std::isnan(v) ? 0.0 : std::clamp(v, 0.0, 1.0);
  const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return static_cast<int>(std::lround(s * 255.0));
}

// Reads a PNG back with stb_image as 8-bit RGB.
std::vector<int> read_png(const fs::path& path, int expect_w, int expect_h) {
  int w = 0, h = 0, comp = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &comp, 3);
  if (!data) {
    ADD_FAILURE() << "stb_image cannot read " << path << ": " << stbi_failure_reason();
    return {};
  }
  EXPECT_EQ(w, expect_w);
  EXPECT_EQ(h, expect_h);
  EXPECT_EQ(comp, 3);
  std::vector<int> bytes(data, data + size_t(w) * size_t(h) * 3);
  stbi_image_free(data);
  return bytes;
}

TEST_F(ImageIo, PngIsExactSrgbAfterExposureAndClamp) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  // Row-major 4x2; each pixel's channels test different values.
  const std::vector<float> rgb = {0.0f,  0.5f,   1.0f,  // pixel 0
                                  2.0f,  0.002f, 0.0031308f,
                                  -1.0f, nan,    inf,
                                  0.18f, 0.25f,  0.75f,
                                  1e-6f, 0.04f,  0.999f,
                                  -inf,  100.0f, 0.5f,
                                  0.1f,  0.2f,   0.3f,
                                  0.6f,  0.7f,   0.8f};
  const fs::path path = dir_ / "out.png";
  icvk::write_png(path, 4, 2, rgb);
  const std::vector<int> back = read_png(path, 4, 2);
  ASSERT_EQ(back.size(), rgb.size());
  for (size_t i = 0; i < rgb.size(); ++i)
    EXPECT_EQ(back[i], srgb_code(static_cast<double>(rgb[i]))) << "value " << rgb[i];
  // Pinned codes, in case the reference formula above were wrong too.
  EXPECT_EQ(back[0], 0);    // 0
  EXPECT_EQ(back[1], 188);  // 0.5
  EXPECT_EQ(back[2], 255);  // 1
  EXPECT_EQ(back[3], 255);  // 2, clamped
  EXPECT_EQ(back[4], 7);    // 0.002, linear segment: 12.92 * 0.002 * 255 = 6.59
  EXPECT_EQ(back[6], 0);    // negative
  EXPECT_EQ(back[7], 0);    // NaN is written as 0 (documented)
  EXPECT_EQ(back[8], 255);  // +inf

  // Exposure multiplies by 2^exposure before the clamp.
  const std::vector<float> grey = {0.25f, 1.0f, 0.125f, 0.25f, 1.0f, 0.125f};
  icvk::write_png(path, 2, 1, grey, 1.0f);
  EXPECT_EQ(read_png(path, 2, 1), (std::vector<int>{188, 255, srgb_code(0.25), 188, 255, srgb_code(0.25)}));
  icvk::write_png(path, 2, 1, grey, -1.0f);
  EXPECT_EQ(read_png(path, 2, 1), (std::vector<int>{srgb_code(0.125), 188, srgb_code(0.0625), srgb_code(0.125), 188,
                                                    srgb_code(0.0625)}));
  EXPECT_EQ(entries(), std::set<std::string>{"out.png"});
}

TEST_F(ImageIo, PngShapeMistakeIsInvalidArgument) {
  EXPECT_THROW(icvk::write_png(dir_ / "bad.png", 2, 2, std::vector<float>(11)), std::invalid_argument);
  EXPECT_THROW(icvk::write_png(dir_ / "bad.png", 0, 2, {}), std::invalid_argument);
  EXPECT_TRUE(entries().empty());
}

// Every writer and check_writable fail the same way, naming the file.
void expect_all_fail(const fs::path& path, const std::string& problem) {
  const std::string expected = path.string() + ": cannot write: " + problem;
  LayeredImage image = layered(7, 3);
  EXPECT_EQ(io_error_of([&] { icvk::check_writable(path); }), expected);
  EXPECT_EQ(io_error_of([&] { icvk::write_exr(path, image); }), expected);
  EXPECT_EQ(io_error_of([&] { icvk::write_png(path, 7, 3, image.layers[0].data); }), expected);
}

TEST_F(ImageIo, MissingDirectoryFileAsDirectoryAndDirectoryAsFileAreErrors) {
  expect_all_fail(dir_ / "no-such-dir" / "out.png", "No such file or directory");
  write_text(dir_ / "plain-file", "x");
  expect_all_fail(dir_ / "plain-file" / "out.png", "Not a directory");
  fs::create_directory(dir_ / "a-dir");
  expect_all_fail(dir_ / "a-dir", "Is a directory");
  EXPECT_EQ(entries(), (std::set<std::string>{"a-dir", "plain-file"}));
  EXPECT_TRUE(fs::is_empty(dir_ / "a-dir"));
}

TEST_F(ImageIo, UnwritableDirectoryAndReadOnlyFileAreErrors) {
  const fs::path locked = dir_ / "locked";
  fs::create_directory(locked);
  write_text(locked / "old.exr", "old");
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(locked.c_str(), W_OK) == 0) GTEST_SKIP() << "running as root: permissions are not enforced";
  expect_all_fail(locked / "out.png", "Permission denied");
  // The existing file is writable but its directory is not: the atomic rename would fail.
  fs::permissions(locked / "old.exr", fs::perms::owner_read | fs::perms::owner_write);
  expect_all_fail(locked / "old.exr", "Permission denied");
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_EQ(read_text(locked / "old.exr"), "old");

  // A read-only file in a writable directory is refused, not replaced.
  fs::permissions(locked / "old.exr", fs::perms::owner_read);
  expect_all_fail(locked / "old.exr", "Permission denied");
  EXPECT_EQ(read_text(locked / "old.exr"), "old");
  EXPECT_EQ(fs::directory_iterator(locked)->path().filename(), "old.exr");
}

TEST_F(ImageIo, CheckWritableDestroysNothingAndLeavesNoProbe) {
  const fs::path existing = dir_ / "render.exr";
  write_text(existing, "precious contents");
  const auto before = fs::last_write_time(existing);
  icvk::check_writable(existing);
  EXPECT_EQ(read_text(existing), "precious contents");
  EXPECT_EQ(fs::last_write_time(existing), before);

  icvk::check_writable(dir_ / "new.png");
  EXPECT_EQ(entries(), std::set<std::string>{"render.exr"});
}

TEST_F(ImageIo, WritesReplaceExistingFilesThroughLinksAndLeaveNoTemporaries) {
  const fs::path exr = dir_ / "out.exr", png = dir_ / "out.png";
  write_text(exr, "old");
  write_text(png, "old");
  const LayeredImage image = layered(7, 3);
  icvk::write_exr(exr, image);
  icvk::write_png(png, 7, 3, image.layers[0].data);
  expect_same(image, icvk::read_exr(exr));
  read_png(png, 7, 3);

  // A symbolic link keeps pointing at the (replaced) file.
  fs::create_symlink("out.exr", dir_ / "link.exr");
  LayeredImage other = layered(2, 2);
  icvk::write_exr(dir_ / "link.exr", other);
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.exr"));
  expect_same(other, icvk::read_exr(exr));
  EXPECT_EQ(entries(), (std::set<std::string>{"link.exr", "out.exr", "out.png"}));
}

// A write that fails halfway (here: the file-size limit, EFBIG) keeps the old file and removes its
// temporary file: what a full disk would do.
TEST_F(ImageIo, FailedWriteKeepsTheOldFileAndRemovesTheTemporary) {
  const fs::path exr = dir_ / "out.exr", png = dir_ / "out.png";
  write_text(exr, "old exr");
  write_text(png, "old png");
  const LayeredImage image = layered(64, 64);

  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  auto* old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 256;  // less than either file, even the well-compressed PNG
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string exr_error = io_error_of([&] { icvk::write_exr(exr, image); });
  const std::string png_error = io_error_of([&] { icvk::write_png(png, 64, 64, image.layers[0].data); });
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);

  EXPECT_EQ(exr_error, exr.string() + ": cannot write: File too large");
  EXPECT_EQ(png_error, png.string() + ": cannot write: File too large");
  EXPECT_EQ(read_text(exr), "old exr");
  EXPECT_EQ(read_text(png), "old png");
  EXPECT_EQ(entries(), (std::set<std::string>{"out.exr", "out.png"}));
}

}  // namespace
