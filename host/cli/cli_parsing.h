// cli_parsing.h: option values several subcommands parse the same way.
#pragma once
#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "ic/ic_settings.h"

namespace icvk::cli {

// "WxH" with both sides in [1, k_max_image_side] and at most k_max_image_pixels pixels.
std::optional<std::pair<uint32_t, uint32_t>> parse_resolution(const std::string& s);
// A CLI11 check of the same, with a message that says what is allowed.
CLI::Validator resolution_check();

// The irradiance-cache options, one per field of ICVK_IC_SETTINGS_FIELDS with a CLI spelling (its
// help text and range), into `in`; ic_settings_from(in) makes the settings.
void add_ic_settings_options(CLI::App* cmd, IcSettingsInput& in, const std::string& group);

}  // namespace icvk::cli
