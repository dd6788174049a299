// Shared by the live tests: the fake GigE cameras started as their own process (the test fails
// when they cannot start), the mimic command, and the comparison of tracked poses with the
// renderer's truth.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mimic/fake_cameras/launch.hpp>
#include <mimic/packets/pose.hpp>
#include <mimic/trajectory_io.hpp>
#include <string>
#include <vector>

#include "support/command.hpp"

namespace live {

inline const std::string kSource = MIMIC_SOURCE_DIR;
inline const std::string kRig = kSource + "/pipelines/rigs/demonstrator.yaml";
inline const std::string kMarker = kSource + "/pipelines/markers/dodecahedron20.yaml";
inline const std::string kTrack = kSource + "/pipelines/track-fake-cameras.yaml";

// A fresh folder per test.
inline std::filesystem::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return mimic_test::temp_dir(std::string("live-") + info->name());
}

// Two fake cameras on a free block of loopback addresses, with serials of this process (Aravis
// discovery sees every fake camera on the machine; these ids are ours alone).
inline std::unique_ptr<mimic::fake_cameras::FakeCamerasProcess> start_cameras(
    const std::filesystem::path& truth, std::vector<std::string> extra = {}) {
  std::string serial_prefix = "T";
  serial_prefix += std::to_string(getpid());
  serial_prefix += '-';
  std::vector<std::string> args{"--rig",           kRig,         "--marker", kMarker,
                                "--address",       "auto",       "--truth",  truth.string(),
                                "--serial-prefix", serial_prefix};
  args.insert(args.end(), extra.begin(), extra.end());
  auto p = std::make_unique<mimic::fake_cameras::FakeCamerasProcess>(MIMIC_FAKE_CAMERAS, args);
  EXPECT_EQ(p->cameras().size(), 2u) << p->output();
  return p;
}

// The mimic command's exit status and output (stdout and stderr).
using Run = mimic_test::CommandResult;
inline Run run(const std::string& cmd) { return mimic_test::run_command(cmd); }

// mimic run pipelines/track-fake-cameras.yaml (track-cameras.yaml's chain, with the loopback
// transport of docs/cameras.md and free-running cameras on one clock) on the given cameras, set
// times on the cameras' clock: the trigger instants of the truth file.
inline Run track(const std::string& cameras, const std::filesystem::path& poses,
                 const std::string& more = "") {
  return run(
      std::string(MIMIC_CLI) + " run " + kTrack + " --quiet --set cameras.cameras=" + cameras +
      " --set cameras.time_origin=camera_clock --set poses.path=" + poses.string() + " " + more);
}

struct Comparison {
  size_t rows = 0, ok = 0, matched = 0;
  std::vector<double> error_mm;  // per matched ok pose
  double median() const {
    auto v = error_mm;
    if (v.empty()) return NAN;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  }
  double max() const {
    return error_mm.empty() ? NAN : *std::max_element(error_mm.begin(), error_mm.end());
  }
};

// The truth row of the trigger a frame set at camera time `t_s` shows: the simulators stamp each
// frame with its trigger instant, which the truth file holds too (to the microsecond).
inline const mimic::MarkerPose* trigger_of(double t_s,
                                           const std::vector<mimic::MarkerPose>& truth) {
  for (const auto& t : truth)
    if (std::abs(t.t_s - t_s) < 1e-4) return &t;
  return nullptr;
}

// Each tracked pose against the truth of its trigger.
inline Comparison compare(const std::vector<mimic::MarkerPose>& poses,
                          const std::vector<mimic::MarkerPose>& truth) {
  Comparison c;
  c.rows = poses.size();
  for (const auto& p : poses) {
    if (p.status != mimic::PoseStatus::ok) continue;
    ++c.ok;
    const mimic::MarkerPose* t = trigger_of(p.t_s, truth);
    if (!t) continue;
    ++c.matched;
    c.error_mm.push_back((p.position_mm - t->position_mm).norm());
  }
  return c;
}

// "camera '<id>' (index i): L of N frames lost (I incomplete, M without a frame for the trigger,
// D discarded)" from aravis_camera's end-of-run report, or all -1 when the line is missing.
struct Losses {
  long lost = -1, slots = -1, incomplete = -1, missed = -1, discarded = -1;
};
inline Losses losses_of(const std::string& output, int index) {
  Losses l;
  const std::string key = "(index " + std::to_string(index) + "): ";
  for (size_t at = output.find(key); at != std::string::npos; at = output.find(key, at + 1)) {
    if (std::sscanf(output.c_str() + at + key.size(),
                    "%ld of %ld frames lost (%ld incomplete, %ld without a frame for the "
                    "trigger, %ld discarded)",
                    &l.lost, &l.slots, &l.incomplete, &l.missed, &l.discarded) == 5)
      return l;
  }
  return Losses{};
}

}  // namespace live
