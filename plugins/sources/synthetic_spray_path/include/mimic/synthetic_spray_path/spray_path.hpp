// A synthetic spray-painting demonstration with ground truth, for the offline chain without
// cameras: the thesis' baking-tray job (§5.2.4, Fig. 5.20) — the
// gun swings side to side in y while advancing in x at constant speed, z held near constant;
// four passes with the turntable turned in between; the spray trigger on during each pass.
// Tracking noise (Gaussian in position and orientation) and lost poses (random dropouts and
// occlusions) are added to the true path.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "mimic/packets/io_event.hpp"
#include "mimic/packets/pose.hpp"

namespace mimic::synthetic {

struct SprayScenario {
  double rate_hz = 25.0;
  int passes = 4;
  double pass_s = 16.0;             // one pass over the tray
  double sweep_amplitude_mm = 400;  // y swing
  double sweep_hz = 0.5;
  double x_begin_mm = 800, x_end_mm = 1600, z_mm = 250;
  double rest_s = 1.0;    // still at the start and at the end
  double turn_s = 1.5;    // turntable: still between passes
  double return_s = 2.0;  // move back to the start of the tray
  // per-axis standard deviation (depth is worse, §4.3.1.7), times noise_scale
  Eigen::Vector3d noise_mm{0.7, 0.7, 1.2};
  double noise_scale = 1.0;
  double noise_deg = 0.6;  // rotation-vector standard deviation per axis
  double dropout = 0.02;   // probability of a lost pose
  int occlusions = 2;      // occlusions of `occlusion_s` each
  double occlusion_s = 0.28;
  uint64_t seed = 1;
  double max_duration_s = 0;  // > 0: cut the demonstration there
};

struct TruePose {
  Eigen::Vector3d position_mm;
  Eigen::Quaterniond orientation;
};

double spray_duration_s(const SprayScenario& s);
TruePose spray_truth(const SprayScenario& s, double t_s);
// Spray and turntable events of the scenario, sorted by time.
std::vector<IoEvent> spray_io(const SprayScenario& s);
// The tracked poses at rate_hz, with noise and lost poses (status lost, reason "occluded").
std::vector<MarkerPose> spray_poses(const SprayScenario& s);
// A scenario with about `poses` poses at 25 Hz (more passes, the last one cut).
SprayScenario spray_scenario_with(size_t poses, uint64_t seed = 1);

// Distance from p to the true curve near time t_s (searched within +-window_s at 1 ms steps,
// then refined on the segment): the geometric error of a filtered sample.
double distance_to_truth(const SprayScenario& s, const Eigen::Vector3d& p, double t_s,
                         double window_s = 1.0);

}  // namespace mimic::synthetic
