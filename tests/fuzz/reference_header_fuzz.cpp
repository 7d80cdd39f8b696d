// reference_header_fuzz.cpp: the reference file's header (src/study/reference.h): the icvk.reference.*
// attributes and the layers a study reads from a reference EXR, and the check whether it fits a
// render. The EXR container is OpenEXR's (fuzzed upstream by OSS-Fuzz); what icvk parses is the
// image read_exr returns, so the input describes one as text:
//   line 1: "W H" (each taken modulo 9: images of up to 8x8 pixels, 0 included)
//   "layer NAME CHANNELS": a layer ("-" names the main layer ""), its pixels a fixed pattern
//   "KEY=VALUE": a string attribute (later lines replace earlier ones)
// IoError, the reader's "file: problem", is the only exception allowed out.
#include <cstdint>
#include <exception>
#include <sstream>
#include <string>

#include "fuzz/fuzz_support.h"
#include "io/image_io.h"
#include "study/reference.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  icvk::LayeredImage im;
  std::string line;
  if (std::getline(in, line)) {
    std::istringstream dims(line);
    unsigned w = 0, h = 0;
    dims >> w >> h;
    im.width = w % 9;
    im.height = h % 9;
  }
  while (std::getline(in, line)) {
    if (line.rfind("layer ", 0) == 0) {
      std::istringstream l(line.substr(6));
      std::string name;
      unsigned channels = 0;
      l >> name >> channels;
      icvk::ImageLayer layer;
      layer.name = name == "-" ? "" : name;
      layer.channels = channels % 5;
      layer.data.assign(size_t{im.width} * im.height * layer.channels, 0.25f);
      for (size_t i = 0; i < layer.data.size(); i += 7) layer.data[i] = float(i) - 3.0f;
      im.layers.push_back(std::move(layer));
    } else if (const size_t eq = line.find('='); eq != std::string::npos) {
      im.attributes[line.substr(0, eq)] = line.substr(eq + 1);
    }
  }
  try {
    const icvk::ReferenceImage ref = icvk::reference_from_exr(im, "fuzz.exr");
    icvk::ReferenceSettings settings;
    std::string why;
    (void)icvk::reference_fits(ref, ref.key, settings, &why);
    settings.spp = 16;
    (void)icvk::reference_fits(ref, "0123456789abcdef", settings, &why);
  } catch (const icvk::IoError&) {
  } catch (const std::exception& e) {
    icvk::fuzz::unexpected_exception("reference_header_fuzz", e.what());
  }
  return 0;
}
