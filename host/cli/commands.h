#pragma once
// Entry points of the icvk subcommands; each returns the process exit code.
#include <string>

namespace icvk::cli {

struct GlobalOptions {
  std::string device;  // --device NAME|INDEX
  bool validation = false;
};

int run_devices(const GlobalOptions& options);

}  // namespace icvk::cli
