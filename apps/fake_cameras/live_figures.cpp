// mimic-live-figures: the live chain's figures on fake GigE Vision cameras. Starts
// mimic-fake-cameras, then drives aravis_camera -> led_blobs -> epipolar_matcher -> marker_pose
// through their plugins (one thread, a stage after the other) and reports, per camera, the frames
// lost per 10,000, the share of frame sets tracked (a pose within 10 mm of the renderer's truth,
// thesis Table 5.4's gross-error bound), and the latency from a frame's timestamp (its trigger
// instant) to its pose leaving marker_pose: median and 99th percentile.
//
//   mimic-live-figures [--frames 1500] [--fps 25] [--packet-loss 0.05] [--packet-size 16000]
//
// A measurement, not a test: the figures depend on the machine and its load.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mimic/fake_cameras/launch.hpp>
#include <mimic/harness.hpp>
#include <mimic/packets/frames.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/trajectory_io.hpp>
#include <string>
#include <vector>

namespace {

struct Args {
  int frames = 1500;
  double fps = 25.0, packet_loss = 0.0;
  int packet_size_bytes = 16000;
  std::string source = MIMIC_SOURCE_DIR;
};

[[noreturn]] void usage_error(const std::string& why) {
  std::cerr << "mimic-live-figures: " << why
            << "\nusage: mimic-live-figures [--frames N] [--fps F] [--packet-loss RATIO] "
               "[--packet-size BYTES] [--source DIR]\n";
  std::exit(2);
}

double number(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end) usage_error(flag + " needs a number, got '" + text + "'");
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; i += 2) {
    const std::string f = argv[i];
    if (i + 1 >= argc) usage_error(f + " needs a value");
    const std::string v = argv[i + 1];
    if (f == "--frames")
      a.frames = static_cast<int>(number(f, v));
    else if (f == "--fps")
      a.fps = number(f, v);
    else if (f == "--packet-loss")
      a.packet_loss = number(f, v);
    else if (f == "--packet-size")
      a.packet_size_bytes = static_cast<int>(number(f, v));
    else if (f == "--source")
      a.source = v;
    else
      usage_error("unknown option '" + f + "'");
  }
  if (a.frames < 1 || !(a.fps > 0) || !(a.packet_loss >= 0 && a.packet_loss <= 1) ||
      a.packet_size_bytes < 0 || a.packet_size_bytes > 65000)
    usage_error("--frames >= 1, --fps > 0, --packet-loss in [0, 1], --packet-size 0..65000");
  return a;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void add_resources(mimic::testing::StageHarness& h, const std::string& rig,
                   const std::string& marker) {
  h.resource("rig", "rig_calibration", "calibration: " + rig);
  h.resource("marker", "marker_model", "file: " + marker);
}

int measure(const Args& a) {
  const std::string rig = a.source + "/pipelines/rigs/demonstrator.yaml";
  const std::string marker = a.source + "/pipelines/markers/dodecahedron20.yaml";
  const auto dir =
      std::filesystem::temp_directory_path() / ("mimic-live-figures-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto truth_file = dir / "truth.csv";
  char loss[32];
  std::snprintf(loss, sizeof loss, "%g", a.packet_loss);
  mimic::fake_cameras::FakeCamerasProcess cams(
      MIMIC_FAKE_CAMERAS,
      {"--rig", rig, "--marker", marker, "--address", "auto", "--truth", truth_file.string(),
       "--packet-loss", loss, "--serial-prefix", "F" + std::to_string(getpid()) + "-"});
  auto camera_stage = std::make_unique<mimic::testing::StageHarness>(
      "aravis_camera",
      "{cameras: [" + cams.address_list() + "], rig: rig, trigger: free_run, fps: " +
          std::to_string(a.fps) + ", sync_tolerance_s: " + std::to_string(0.25 / a.fps) +
          ", packet_socket: false, packet_size_bytes: " + std::to_string(a.packet_size_bytes) +
          ", packet_resend: false, shared_clock: true, time_origin: camera_clock, "
          "max_consecutive_lost: 0, max_frames: " +
          std::to_string(a.frames) + "}");
  auto& camera = *camera_stage;
  add_resources(camera, rig, marker);
  mimic::testing::StageHarness blobs("led_blobs"), match("epipolar_matcher"), pose("marker_pose");
  for (auto* h : {&blobs, &match, &pose}) add_resources(*h, rig, marker);

  std::vector<long> lost(2, 0);
  std::vector<double> latency_ms;
  std::vector<mimic::MarkerPose> poses;
  long sets = 0;
  while (camera.produce()) {
    for (const auto& p : camera.packets("frames")) {
      const auto& fs = p.get<mimic::FrameSet>();
      ++sets;
      for (size_t c = 0; c < fs.cameras.size() && c < 2; ++c) lost[c] += !fs.cameras[c].ok;
      blobs.push("frames", p);
      for (const auto& b : blobs.packets("blobs")) match.push("blobs", b);
      for (const auto& m : match.packets("candidates")) pose.push("candidates", m);
      const double t_out = now_s();
      for (const auto& q : pose.outputs<mimic::MarkerPose>("pose")) {
        latency_ms.push_back((t_out - fs.t_s) * 1e3);
        poses.push_back(q);
      }
      for (auto* h : {&blobs, &match, &pose}) h->clear();
    }
    camera.clear();
  }
  camera.end();
  for (const auto& w : camera.warnings()) std::cerr << "  " << w << "\n";
  camera_stage.reset();  // closing the cameras talks to them: before they stop
  cams.stop();
  const auto truth = mimic::read_pose_csv(truth_file);
  std::map<long long, const mimic::MarkerPose*> by_us;
  for (const auto& t : truth) by_us[std::llround(t.t_s * 1e4)] = &t;
  long tracked = 0;
  for (const auto& p : poses) {
    auto it = by_us.find(std::llround(p.t_s * 1e4));
    if (p.status == mimic::PoseStatus::ok && it != by_us.end() &&
        (p.position_mm - it->second->position_mm).norm() < 10.0)
      ++tracked;
  }
  std::filesystem::remove_all(dir);
  std::printf(
      "fps %.0f, packet loss %.1f %%, %ld frame sets: lost per 10,000 frames: camera 0 %.0f, "
      "camera 1 %.0f; tracked %.1f %%; latency trigger -> pose median %.1f ms, p99 %.1f ms\n",
      a.fps, a.packet_loss * 100, sets, sets ? 1e4 * lost[0] / sets : NAN,
      sets ? 1e4 * lost[1] / sets : NAN, sets ? 100.0 * tracked / sets : NAN,
      percentile(latency_ms, 0.5), percentile(latency_ms, 0.99));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return measure(parse(argc, argv));
  } catch (const std::exception& e) {
    std::cerr << "mimic-live-figures: " << e.what() << "\n";
    return 1;
  }
}
