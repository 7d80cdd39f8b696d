// OpenEXR output and input (image_io.h). The channel naming is the one documented on ImageLayer;
// read_exr accepts exactly what write_exr produces, so a round trip is lossless and a file from
// elsewhere with other channels fails with a message instead of being half-read.
#include <fcntl.h>
#include <unistd.h>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <ImfVersion.h>

#include <cerrno>
#include <climits>
#include <map>
#include <set>

#include "io/atomic_file.h"
#include "io/image_io.h"

namespace icvk {
namespace {

const std::vector<std::string> k_rgb = {"R", "G", "B"};
const std::vector<std::string> k_single = {"Z"};

const std::vector<std::string>& suffixes_for(uint32_t channels) { return channels == 1 ? k_single : k_rgb; }

std::string channel_name(const std::string& layer, const std::string& suffix) {
  return layer.empty() ? suffix : layer + "." + suffix;
}

// Shape errors are the caller's bug, not an I/O condition: std::invalid_argument.
void validate(const std::filesystem::path& path, const LayeredImage& image) {
  const std::string where = path.string() + ": ";
  if (image.width == 0 || image.height == 0 || image.width > INT_MAX || image.height > INT_MAX)
    throw std::invalid_argument(where + "image size " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " is not writable");
  if (image.layers.empty()) throw std::invalid_argument(where + "image has no layers");
  const size_t pixels = size_t{image.width} * image.height;
  std::set<std::string> names;
  for (const ImageLayer& layer : image.layers) {
    const std::string what = where + "layer '" + layer.name + "'";
    if (layer.channels != 1 && layer.channels != 3)
      throw std::invalid_argument(what + " has " + std::to_string(layer.channels) +
                                  " channels; only 1 or 3 are supported");
    if (layer.data.size() != pixels * layer.channels)
      throw std::invalid_argument(what + " has " + std::to_string(layer.data.size()) + " floats, expected " +
                                  std::to_string(image.width) + "*" + std::to_string(image.height) + "*" +
                                  std::to_string(layer.channels) + " = " + std::to_string(pixels * layer.channels));
    if (!names.insert(layer.name).second) throw std::invalid_argument(what + " appears twice");
  }
}

// Lets OpenEXR write through AtomicFile (it seeks back to fill in the offset table at the end).
class AtomicOStream : public Imf::OStream {
 public:
  explicit AtomicOStream(AtomicFile& file) : Imf::OStream(file.path().c_str()), file_(file) {}
  void write(const char c[], int n) override { file_.write(c, static_cast<size_t>(n)); }
  uint64_t tellp() override { return file_.tell(); }
  void seekp(uint64_t pos) override { file_.seek(pos); }

 private:
  AtomicFile& file_;
};

// Errors OpenEXR would word vaguely: the file is missing, unreadable, or not an EXR at all.
void check_is_exr(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw_io_error(path, "cannot read", errno);
  char magic[4] = {};
  const ssize_t n = ::read(fd, magic, sizeof magic);
  const int err = errno;
  ::close(fd);
  if (n < 0) throw_io_error(path, "cannot read", err);
  if (n < static_cast<ssize_t>(sizeof magic) || !Imf::isImfMagic(magic))
    throw_io_error(path, "not an OpenEXR file");
}

// The header: size, ZIP, one FLOAT channel per layer component, the string attributes.
Imf::Header make_header(const std::filesystem::path& path, const LayeredImage& image) {
  Imf::Header header(static_cast<int>(image.width), static_cast<int>(image.height));
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const auto& [name, value] : image.attributes) {
    if (name.empty() || header.find(name) != header.end())
      throw std::invalid_argument(path.string() + ": attribute name '" + name + "' is empty or reserved by OpenEXR");
    header.insert(name, Imf::StringAttribute(value));
  }
  for (const ImageLayer& layer : image.layers)
    for (const std::string& suffix : suffixes_for(layer.channels))
      header.channels().insert(channel_name(layer.name, suffix), Imf::Channel(Imf::FLOAT));
  return header;
}

// One slice per channel into the interleaved layer data (for writing and, into the freshly
// allocated layers, for reading).
Imf::FrameBuffer make_frame(const std::vector<ImageLayer>& layers, const Imath::Box2i& window, uint32_t width) {
  Imf::FrameBuffer frame;
  for (const ImageLayer& layer : layers) {
    const std::vector<std::string>& suffixes = suffixes_for(layer.channels);
    const size_t x_stride = sizeof(float) * layer.channels;
    for (size_t c = 0; c < suffixes.size(); ++c)
      frame.insert(channel_name(layer.name, suffixes[c]),
                   Imf::Slice::Make(Imf::FLOAT, layer.data.data() + c, window, x_stride, x_stride * width));
  }
  return frame;
}

}  // namespace

void write_exr(const std::filesystem::path& path, const LayeredImage& image) {
  validate(path, image);
  try {
    const Imf::Header header = make_header(path, image);
    const Imf::FrameBuffer frame = make_frame(image.layers, header.dataWindow(), image.width);
    AtomicFile file(path);
    {
      AtomicOStream stream(file);
      Imf::OutputFile out(stream, header);
      out.setFrameBuffer(frame);
      out.writePixels(static_cast<int>(image.height));
    }  // the destructor writes the offset table; a failure there marks `file` failed
    file.commit();
  } catch (const IoError&) {
    throw;
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw_io_error(path, std::string("cannot write EXR: ") + e.what());
  }
}

LayeredImage read_exr(const std::filesystem::path& path) {
  check_is_exr(path);
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& header = in.header();
    const Imath::Box2i window = header.dataWindow();
    LayeredImage image;
    image.width = static_cast<uint32_t>(window.max.x - window.min.x + 1);
    image.height = static_cast<uint32_t>(window.max.y - window.min.y + 1);

    // Group the channels by layer: the name before the last '.', or "" when there is none.
    std::map<std::string, std::set<std::string>> layers;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
      if (it.channel().xSampling != 1 || it.channel().ySampling != 1)
        throw_io_error(path, std::string("channel '") + it.name() + "' is subsampled, which icvk does not read");
      const std::string name = it.name();
      const size_t dot = name.rfind('.');
      layers[dot == std::string::npos ? "" : name.substr(0, dot)].insert(
          dot == std::string::npos ? name : name.substr(dot + 1));
    }

    const size_t pixels = size_t{image.width} * image.height;
    image.layers.reserve(layers.size());
    for (const auto& [name, suffixes] : layers) {
      ImageLayer layer;
      layer.name = name;
      if (suffixes == std::set<std::string>(k_single.begin(), k_single.end())) layer.channels = 1;
      else if (suffixes == std::set<std::string>(k_rgb.begin(), k_rgb.end())) layer.channels = 3;
      else {
        std::string list;
        for (const std::string& s : suffixes) list += (list.empty() ? "" : ", ") + channel_name(name, s);
        throw_io_error(path, "layer '" + name + "' has channels " + list + "; icvk reads R, G, B or a single Z");
      }
      layer.data.assign(pixels * layer.channels, 0.0f);
      image.layers.push_back(std::move(layer));
    }

    in.setFrameBuffer(make_frame(image.layers, window, image.width));
    in.readPixels(window.min.y, window.max.y);

    for (auto it = header.begin(); it != header.end(); ++it)
      if (const auto* s = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
        image.attributes[it.name()] = s->value();
    return image;
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    throw_io_error(path, std::string("cannot read EXR: ") + e.what());
  }
}

}  // namespace icvk
