// `mimic serve` in a build without cpp-httplib or nlohmann-json (see .ci/setup).
#include <iostream>
#include <mimic/cli/commands.hpp>
#include <string>
#include <vector>

namespace mimic::cli {
int serve_command(const std::vector<std::string>&) {
  std::cerr << "mimic: serve: this build has no web server (install libcpp-httplib-dev and "
               "nlohmann-json3-dev, see .ci/setup, and rebuild)\n";
  return 1;
}
}  // namespace mimic::cli
