#include "util/version.h"

namespace icvk {
std::string_view version() { return ICVK_VERSION_STRING; }
}  // namespace icvk
