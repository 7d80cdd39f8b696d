#include "cli_parsing.h"

#include <charconv>

#include "scene/scene.h"

namespace icvk::cli {

std::optional<std::pair<uint32_t, uint32_t>> parse_resolution(const std::string& s) {
  const size_t x = s.find_first_of("xX");
  if (x == std::string::npos) return std::nullopt;
  auto side = [](const char* begin, const char* end) -> std::optional<uint32_t> {
    uint32_t v = 0;
    const auto [ptr, ec] = std::from_chars(begin, end, v);
    if (ec != std::errc() || ptr != end || begin == end || v < 1 || v > k_max_image_side) return std::nullopt;
    return v;
  };
  const std::optional<uint32_t> w = side(s.data(), s.data() + x), h = side(s.data() + x + 1, s.data() + s.size());
  if (!w || !h || uint64_t(*w) * *h > k_max_image_pixels) return std::nullopt;
  return std::pair(*w, *h);
}

CLI::Validator resolution_check() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (parse_resolution(s)) return {};
        return "resolution '" + s + "' is not WxH with W and H in [1, " + std::to_string(k_max_image_side) +
               "] and W*H at most " + std::to_string(k_max_image_pixels) + " pixels";
      },
      "WxH", "resolution");
}

}  // namespace icvk::cli
