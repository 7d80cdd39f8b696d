#pragma once
// Reading the environment variables icvk honours (ICVK_DEVICE, ICVK_VALIDATION, ...).
#include <string>

namespace icvk {
// The variable's value, or `fallback` when it is unset or empty.
std::string env_string(const char* name, const std::string& fallback = "");
// True when the variable is 1, true, yes or on.
bool env_flag(const char* name);
// The variable as a positive number, or `fallback` when unset, empty, not a number or <= 0.
double env_positive_number(const char* name, double fallback);
}  // namespace icvk
