#include "mimic/fake_cameras/tool_args.hpp"

namespace mimic::fake_cameras {

namespace {

double number(const std::string& flag, const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(flag + " needs a number, got '" + text + "'");
}

// "AxB" split at `sep` into two numbers, or a UsageError naming `shape`.
std::pair<double, double> pair_of(const std::string& flag, const std::string& v, char sep,
                                  const std::string& shape) {
  const auto at = v.find(sep);
  if (at == std::string::npos) throw UsageError(flag + " needs " + shape + ", got '" + v + "'");
  return {number(flag, v.substr(0, at)), number(flag, v.substr(at + 1))};
}

void apply(ToolArgs& a, const std::string& f, const std::string& v) {
  if (f == "--rig")
    a.rig = v;
  else if (f == "--marker")
    a.marker = v;
  else if (f == "--cameras")
    a.cameras = static_cast<int>(number(f, v));
  else if (f == "--address")
    a.address = v;
  else if (f == "--scenario")
    a.scenario = v;
  else if (f == "--seed")
    a.seed = static_cast<int64_t>(number(f, v));
  else if (f == "--pixel-format")
    a.pixel_format = v;
  else if (f == "--packet-loss")
    a.packet_loss = number(f, v);
  else if (f == "--truth")
    a.truth = v;
  else if (f == "--duration")
    a.duration_s = number(f, v);
  else if (f == "--serial-prefix")
    a.serial_prefix = v;
  else if (f == "--software-fps")
    a.software_fps = number(f, v);
  else if (f == "--sensor") {
    const auto [w, h] = pair_of(f, v, 'x', "WIDTHxHEIGHT");
    a.sensor = {static_cast<int>(w), static_cast<int>(h)};
    if (a.sensor->first < 1 || a.sensor->second < 1) throw UsageError("--sensor needs sizes >= 1");
  } else if (f == "--remove") {
    const auto [camera, seconds] = pair_of(f, v, '@', "CAMERA@SECONDS");
    a.remove = {static_cast<int>(camera), seconds};
  } else
    throw UsageError("unknown option '" + f + "'");
}

void check(const ToolArgs& a) {
  if (a.rig.empty() || a.marker.empty()) throw UsageError("--rig and --marker are required");
  if (a.pixel_format != "bayer_rggb8" && a.pixel_format != "rgb8")
    throw UsageError("--pixel-format is bayer_rggb8 or rgb8, not '" + a.pixel_format + "'");
  if (!(a.packet_loss >= 0.0 && a.packet_loss <= 1.0))
    throw UsageError("--packet-loss is a ratio in [0, 1]");
  if (!(a.software_fps > 0.0)) throw UsageError("--software-fps must be > 0");
  if (a.remove && (a.remove->first < 0 || a.remove->second < 0))
    throw UsageError("--remove needs a camera index >= 0 and seconds >= 0");
}

}  // namespace

ToolArgs parse_tool_args(const std::vector<std::string>& args) {
  ToolArgs a;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& f = args[i];
    if (f == "--help" || f == "-h") throw UsageError("serves simulated GigE Vision cameras");
    if (i + 1 >= args.size()) throw UsageError(f + " needs a value");
    apply(a, f, args[++i]);
  }
  check(a);
  return a;
}

ServerOptions server_options(const ToolArgs& a, const RigCalibration& rig,
                             const std::string& base_address) {
  ServerOptions o;
  o.cameras = a.cameras.value_or(static_cast<int>(rig.cameras.size()));
  o.base_address = base_address;
  o.serial_prefix = a.serial_prefix;
  o.packet_loss = a.packet_loss;
  o.software_fps = a.software_fps;
  o.sensor_width = a.sensor ? a.sensor->first : rig.image_width;
  o.sensor_height = a.sensor ? a.sensor->second : rig.image_height;
  return o;
}

std::vector<std::string> alias_addresses(const ServerOptions& o) {
  std::vector<std::string> aliases;
  for (int i = 0; i < o.cameras; ++i)
    if (loopback_address(o.base_address, i) != "127.0.0.1")
      aliases.push_back(loopback_address(o.base_address, i));
  return aliases;
}

}  // namespace mimic::fake_cameras
