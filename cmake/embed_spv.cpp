// Build tool: writes a SPIR-V binary as comma-separated 32-bit words for #include into a C array.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: icvk_embed_spv in.spv out.inc\n");
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) {
    std::fprintf(stderr, "icvk_embed_spv: cannot read %s\n", argv[1]);
    return 1;
  }
  if (bytes.empty() || bytes.size() % 4 != 0) {
    std::fprintf(stderr, "icvk_embed_spv: %s is not a SPIR-V binary (%zu bytes)\n", argv[1], bytes.size());
    return 1;
  }
  std::FILE* out = std::fopen(argv[2], "w");
  if (!out) {
    std::fprintf(stderr, "icvk_embed_spv: cannot write %s\n", argv[2]);
    return 1;
  }
  for (size_t i = 0; i < bytes.size(); i += 4) {
    uint32_t w = 0;
    for (int b = 3; b >= 0; --b) w = (w << 8) | static_cast<unsigned char>(bytes[i + static_cast<size_t>(b)]);
    std::fprintf(out, "0x%08x,%s", w, (i / 4) % 8 == 7 ? "\n" : "");
  }
  std::fprintf(out, "\n");
  return std::fclose(out) == 0 ? 0 : 1;
}
