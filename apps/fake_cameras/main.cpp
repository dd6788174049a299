// mimic-fake-cameras: GigE Vision cameras without hardware. Serves the synthetic rig's marker
// pictures from N Aravis GigE simulators on loopback addresses, so that aravis_camera (and any
// GigE Vision client) discovers and opens them over GVCP/GVSP as it would real cameras.
//
//   mimic-fake-cameras --rig pipelines/rigs/demonstrator.yaml
//     --marker pipelines/markers/dodecahedron20.yaml [--cameras 2] [--address 127.0.0.1|auto]
//     [--scenario spray] [--seed 1] [--pixel-format bayer_rggb8|rgb8] [--packet-loss 0.05]
//     [--truth truth.csv] [--remove CAMERA@SECONDS] [--duration SECONDS] [--serial-prefix S]
//     [--software-fps 25] [--sensor WIDTHxHEIGHT]
//
// Prints one line per camera, "camera <index> <address> <device id>", then "ready", and serves
// until SIGINT or SIGTERM (or --duration). --truth writes the pose behind every trigger (the
// pose CSV of poses_csv: frame = triggers since the first, t = realtime of the trigger in s).
// --remove takes a camera off the network that many seconds after "ready" ("removed <index>").
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <mimic/marker_model.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/part_file.hpp>
#include <mimic/rig_calibration.hpp>
#include <mimic/trajectory_io.hpp>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mimic/fake_cameras/loopback_aliases.hpp"
#include "mimic/fake_cameras/scene_frames.hpp"
#include "mimic/fake_cameras/server.hpp"

namespace fc = mimic::fake_cameras;

namespace {

struct Args {
  std::string rig, marker, scenario = "spray", pixel_format = "bayer_rggb8", truth;
  std::optional<int> cameras;
  std::string address = "127.0.0.1";
  std::string serial_prefix = "MIMIC";
  double packet_loss = 0.0, duration_s = 0.0, software_fps = 25.0;
  int64_t seed = 1;
  std::optional<std::pair<int, double>> remove;
  std::optional<std::pair<int, int>> sensor;
};

[[noreturn]] void usage_error(const std::string& why) {
  std::cerr << "mimic-fake-cameras: " << why
            << "\nusage: mimic-fake-cameras --rig FILE --marker FILE [--cameras N] [--address "
               "A|auto] [--scenario NAME] [--seed N] [--pixel-format bayer_rggb8|rgb8] "
               "[--packet-loss RATIO] [--truth FILE] [--remove CAMERA@SECONDS] [--duration S] "
               "[--serial-prefix S] [--software-fps F] [--sensor WIDTHxHEIGHT]\n";
  std::exit(2);
}

double number(const std::string& flag, const std::string& text) {
  try {
    size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  usage_error(flag + " needs a number, got '" + text + "'");
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (f == "--help" || f == "-h") usage_error("serves simulated GigE Vision cameras");
    if (i + 1 >= argc) usage_error(f + " needs a value");
    const std::string v = argv[++i];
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
      const auto x = v.find('x');
      if (x == std::string::npos) usage_error("--sensor needs WIDTHxHEIGHT, got '" + v + "'");
      a.sensor = {static_cast<int>(number(f, v.substr(0, x))),
                  static_cast<int>(number(f, v.substr(x + 1)))};
      if (a.sensor->first < 1 || a.sensor->second < 1) usage_error("--sensor needs sizes >= 1");
    } else if (f == "--remove") {
      const auto at = v.find('@');
      if (at == std::string::npos) usage_error("--remove needs CAMERA@SECONDS, got '" + v + "'");
      a.remove = {static_cast<int>(number(f, v.substr(0, at))), number(f, v.substr(at + 1))};
    } else
      usage_error("unknown option '" + f + "'");
  }
  if (a.rig.empty() || a.marker.empty()) usage_error("--rig and --marker are required");
  if (a.pixel_format != "bayer_rggb8" && a.pixel_format != "rgb8")
    usage_error("--pixel-format is bayer_rggb8 or rgb8, not '" + a.pixel_format + "'");
  if (!(a.packet_loss >= 0.0 && a.packet_loss <= 1.0))
    usage_error("--packet-loss is a ratio in [0, 1]");
  if (!(a.software_fps > 0.0)) usage_error("--software-fps must be > 0");
  return a;
}

// Whether UDP port 3956 (GVCP) is free on `address`.
bool gvcp_port_free(const std::string& address) {
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  if (s < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(3956);
  inet_pton(AF_INET, address.c_str(), &a.sin_addr);
  const bool ok = bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  close(s);
  return ok;
}

// A block of `n` consecutive loopback addresses whose GVCP port is free, away from 127.0.0.x
// (where a demonstration may run), chosen at random so that concurrent runs rarely meet.
std::string free_block(int n) {
  std::mt19937 rng(
      static_cast<unsigned>(getpid()) ^
      static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count()));
  for (int attempt = 0; attempt < 200; ++attempt) {
    const std::string base =
        "127." + std::to_string(16 + rng() % 200) + "." + std::to_string(rng() % 250) + ".1";
    bool free = true;
    for (int i = 0; i < n && free; ++i) free = gvcp_port_free(fc::loopback_address(base, i));
    if (free) return base;
  }
  throw std::runtime_error("no free block of " + std::to_string(n) +
                           " loopback addresses with UDP port 3956 free");
}

int serve(const Args& a) {
  const auto rig = mimic::read_rig_calibration(a.rig);
  const auto marker = mimic::read_marker_model(a.marker);
  mimic::sim::ScenarioOptions so;
  so.fps = a.software_fps;
  so.seed = static_cast<uint64_t>(a.seed);
  so.colour_count = static_cast<int>(marker.colours.size());
  mimic::sim::RenderConfig rc;
  rc.format = a.pixel_format == "rgb8" ? mimic::PixelFormat::rgb8 : mimic::PixelFormat::bayer_rggb8;
  rc.seed = static_cast<uint64_t>(a.seed);
  auto scene =
      std::make_shared<fc::SceneFrames>(rig, marker, rc, mimic::sim::make_scenario(a.scenario, so));

  fc::ServerOptions o;
  o.cameras = a.cameras.value_or(static_cast<int>(rig.cameras.size()));
  o.base_address = a.address == "auto" ? free_block(o.cameras) : a.address;
  o.serial_prefix = a.serial_prefix;
  o.packet_loss = a.packet_loss;
  o.software_fps = a.software_fps;
  // By default the sensor is the calibrated image: a client asking for more is refused.
  o.sensor_width = a.sensor ? a.sensor->first : rig.image_width;
  o.sensor_height = a.sensor ? a.sensor->second : rig.image_height;
  std::vector<std::string> aliases;
  for (int i = 0; i < o.cameras; ++i)
    if (fc::loopback_address(o.base_address, i) != "127.0.0.1")
      aliases.push_back(fc::loopback_address(o.base_address, i));
  fc::set_loopback_aliases(aliases);

  std::optional<mimic::PartFile> truth;
  std::mutex truth_mu;
  if (!a.truth.empty()) {
    truth.emplace(a.truth, "mimic-fake-cameras");
    truth->stream() << mimic::kPoseCsvHeader << '\n';
  }
  auto on_frame = [&](const fc::SceneFrame& f, double t_trigger_s) {
    if (!truth) return;
    mimic::MarkerPose p;
    p.frame = f.frame;
    p.t_s = t_trigger_s;
    p.position_mm = f.truth.position_mm;
    p.orientation = f.truth.orientation;
    p.status = mimic::PoseStatus::ok;
    std::lock_guard lock(truth_mu);
    truth->stream() << mimic::format_pose_row(p) << '\n';
  };

  // Signals are taken synchronously by this thread; every other thread (Aravis's) blocks them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  fc::Server server(scene, o, on_frame);
  for (int i = 0; i < server.cameras(); ++i)
    std::printf("camera %d %s %s\n", i, server.address(i).c_str(), server.device_id(i).c_str());
  std::printf("ready\n");
  std::fflush(stdout);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  bool removed = false;
  for (;;) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (a.duration_s > 0 && elapsed >= a.duration_s) break;
    if (a.remove && !removed && elapsed >= a.remove->second) {
      server.remove(a.remove->first);
      removed = true;
      std::printf("removed %d\n", a.remove->first);
      std::fflush(stdout);
    }
    const timespec slice{0, 20'000'000};
    if (sigtimedwait(&signals, nullptr, &slice) > 0) break;
  }
  for (int i = 0; i < server.cameras(); ++i)
    if (server.unfilled(i) > 0)
      std::cerr << "mimic-fake-cameras: camera " << i << ": " << server.unfilled(i)
                << " frames sent black (the client set another pixel format than " << a.pixel_format
                << ")\n";
  std::lock_guard lock(truth_mu);
  if (truth) truth->commit();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse(argc, argv);
  if (a.remove && (a.remove->first < 0 || a.remove->second < 0))
    usage_error("--remove needs a camera index >= 0 and seconds >= 0");
  try {
    return serve(a);
  } catch (const std::exception& e) {
    std::cerr << "mimic-fake-cameras: " << e.what() << "\n";
    return 1;
  }
}
