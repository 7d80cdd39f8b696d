#include "cli_parsing.h"

#include <charconv>
#include <type_traits>
#include <vector>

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

namespace {

// One option per field type: floats and uints as values (uints in [1, cli_max] when it is not 0),
// bools as flags, enums by their names.
CLI::Option* add_ic_option(CLI::App* cmd, const char* name, const char* help, uint32_t, std::optional<float>& v) {
  return cmd->add_option(name, v, help);
}
CLI::Option* add_ic_option(CLI::App* cmd, const char* name, const char* help, uint32_t cli_max,
                           std::optional<uint32_t>& v) {
  CLI::Option* o = cmd->add_option(name, v, help);
  if (cli_max) o->check(CLI::Range(1u, cli_max));
  return o;
}
// A flag turns the field on, a lone "--no-..." flag turns it off; "--x,!--no-x" is both.
CLI::Option* add_ic_option(CLI::App* cmd, const char* name, const char* help, uint32_t, std::optional<bool>& v) {
  const std::string spec = name;
  const bool turns_off = spec.rfind("--no-", 0) == 0 && spec.find(',') == std::string::npos;
  return cmd->add_flag_function(spec, [&v, turns_off](int64_t count) { v = !turns_off && count > 0; }, help);
}
template <class E>
  requires std::is_enum_v<E>
CLI::Option* add_ic_option(CLI::App* cmd, const char* name, const char* help, uint32_t, std::optional<E>& v) {
  const std::span<const char* const> names = ic_enum_names(E{});
  return cmd
      ->add_option_function<std::string>(
          name, [&v](const std::string& s) { v = ic_enum_from_name<E>(s); }, help)
      ->check(CLI::IsMember(std::vector<std::string>(names.begin(), names.end())));
}

}  // namespace

void add_ic_settings_options(CLI::App* cmd, IcSettingsInput& in, const std::string& group) {
#define ICVK_IC_CLI_OPTION(type, member, value, cli, help, cli_max, out, records) \
  if (const char* name = cli) add_ic_option(cmd, name, help, cli_max, in.member)->group(group);
  ICVK_IC_SETTINGS_FIELDS(ICVK_IC_CLI_OPTION)
#undef ICVK_IC_CLI_OPTION
}

}  // namespace icvk::cli
