// mimic-fake-cameras' command line, and the server options it asks for, on plain data.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mimic/fake_cameras/server.hpp"
#include "mimic/rig_calibration.hpp"

namespace mimic::fake_cameras {

struct ToolArgs {
  std::string rig, marker, scenario = "spray", pixel_format = "bayer_rggb8", truth;
  std::optional<int> cameras;
  std::string address = "127.0.0.1";  // or "auto": a free block (free_block in the tool)
  std::string serial_prefix = "MIMIC";
  double packet_loss = 0.0, duration_s = 0.0, software_fps = 25.0;
  int64_t seed = 1;
  std::optional<std::pair<int, double>> remove;  // camera, seconds after "ready"
  std::optional<std::pair<int, int>> sensor;     // width, height in px
};

// A command line the tool cannot run with (the message says which flag and why); --help too.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// argv[1..]; throws UsageError.
ToolArgs parse_tool_args(const std::vector<std::string>& args);

// The simulated cameras for `a` on `rig`: every camera of the rig unless --cameras, a sensor of
// the calibrated image size unless --sensor (a client asking for more is refused), at
// `base_address` (the --address, resolved when it was "auto").
ServerOptions server_options(const ToolArgs& a, const RigCalibration& rig,
                             const std::string& base_address);

// The addresses of the cameras other than 127.0.0.1, which the loopback interface must list.
std::vector<std::string> alias_addresses(const ServerOptions& o);

}  // namespace mimic::fake_cameras
