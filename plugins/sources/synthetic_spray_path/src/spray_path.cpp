#include "mimic/synthetic_spray_path/spray_path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "mimic/geometry/quaternion_interp.hpp"
#include "mimic/geometry/rotation.hpp"

namespace mimic::synthetic {

namespace {
// Minimum-jerk blend 0..1 (smooth start and stop).
double min_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

Eigen::Quaterniond gun(double tilt_rad, double yaw_rad) {
  // The gun points down (tool z toward -z of the base), tilts about x with the swing.
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(tilt_rad, Eigen::Vector3d::UnitX()) *
                            Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()));
}

// During a pass, local time tau in [0, pass_s].
TruePose in_pass(const SprayScenario& s, int pass, double tau) {
  const double w = 2 * std::numbers::pi * s.sweep_hz;
  const double x = s.x_begin_mm + (s.x_end_mm - s.x_begin_mm) * tau / s.pass_s;
  // The swing starts at rest: its amplitude ramps in over the first half period so that the speed
  // is continuous with the still phases.
  const double ramp =
      min_jerk(tau / (0.5 / s.sweep_hz)) * min_jerk((s.pass_s - tau) / (0.5 / s.sweep_hz));
  const double y = s.sweep_amplitude_mm * ramp * std::sin(w * tau);
  const double z = s.z_mm + 4.0 * std::sin(0.4 * w * tau + pass);
  const double tilt = 0.17 * ramp * std::cos(w * tau);  // ~10 deg wrist swing
  const double yaw = 0.05 * std::sin(0.25 * w * tau) + 0.02 * pass;
  return {{x, y, z}, gun(tilt, yaw)};
}
}  // namespace

double spray_duration_s(const SprayScenario& s) {
  double d = 2 * s.rest_s + s.passes * s.pass_s + (s.passes - 1) * (s.turn_s + s.return_s);
  if (s.max_duration_s > 0) d = std::min(d, s.max_duration_s);
  return d;
}

TruePose spray_truth(const SprayScenario& s, double t) {
  t = std::max(0.0, t);
  if (t < s.rest_s) return in_pass(s, 0, 0.0);
  double tau = t - s.rest_s;
  const double cycle = s.pass_s + s.turn_s + s.return_s;
  for (int p = 0; p < s.passes; ++p) {
    if (tau <= s.pass_s) return in_pass(s, p, tau);
    if (p + 1 == s.passes) return in_pass(s, p, s.pass_s);  // final rest
    const double r = tau - s.pass_s;
    if (r <= s.turn_s) return in_pass(s, p, s.pass_s);
    if (r <= s.turn_s + s.return_s) {
      const TruePose a = in_pass(s, p, s.pass_s), b = in_pass(s, p + 1, 0.0);
      const double u = min_jerk((r - s.turn_s) / s.return_s);
      return {a.position_mm + u * (b.position_mm - a.position_mm),
              slerp(a.orientation, b.orientation, u)};
    }
    tau -= cycle;
  }
  return in_pass(s, s.passes - 1, s.pass_s);
}

std::vector<IoEvent> spray_io(const SprayScenario& s) {
  std::vector<IoEvent> io;
  const double cycle = s.pass_s + s.turn_s + s.return_s;
  const double end = spray_duration_s(s);
  for (int p = 0; p < s.passes; ++p) {
    const double t0 = s.rest_s + p * cycle;
    if (t0 >= end) break;
    io.push_back({t0 + 0.02, "spray", 1});
    io.push_back({std::min(t0 + s.pass_s, end - 0.01), "spray", 0});
    if (p + 1 < s.passes && t0 + s.pass_s + s.turn_s < end) {
      io.push_back({t0 + s.pass_s + 0.2, "turntable", 1});
      io.push_back({t0 + s.pass_s + s.turn_s - 0.2, "turntable", 0});
    }
  }
  return io;
}

std::vector<MarkerPose> spray_poses(const SprayScenario& s) {
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double dt = 1.0 / s.rate_hz;
  const size_t n = size_t(std::floor(spray_duration_s(s) * s.rate_hz)) + 1;
  std::vector<double> occ_begin;
  for (int k = 0; k < s.occlusions; ++k)
    occ_begin.push_back(spray_duration_s(s) * (k + 1) / (s.occlusions + 1) + 0.37);
  std::vector<MarkerPose> out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    MarkerPose p;
    p.frame = int64_t(i);
    p.t_s = double(i) * dt;
    const TruePose tp = spray_truth(s, p.t_s);
    const Eigen::Vector3d e(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d r(n01(rng), n01(rng), n01(rng));
    const bool dropped = u01(rng) < s.dropout;
    bool occluded = false;
    for (double b : occ_begin) occluded |= p.t_s >= b && p.t_s < b + s.occlusion_s;
    p.position_mm = tp.position_mm + e.cwiseProduct(s.noise_mm * s.noise_scale);
    const Eigen::Vector3d rv = r * (s.noise_deg * std::numbers::pi / 180.0);
    p.orientation =
        (tp.orientation * Eigen::Quaterniond(Eigen::AngleAxisd(
                              rv.norm(), rv.norm() > 0 ? Eigen::Vector3d(rv.normalized())
                                                       : Eigen::Vector3d::UnitX())))
            .normalized();
    p.orientation = quaternion_positive_w(p.orientation);  // trackers do this
    p.status = (dropped || occluded) ? PoseStatus::lost : PoseStatus::ok;
    if (p.status == PoseStatus::lost) {
      p.lost_reason = occluded ? "occluded" : "too few LEDs";
      p.position_mm.setZero();
      p.orientation.setIdentity();
    } else {
      p.leds_used = 6;
      p.rms_px = 0.3;
    }
    out.push_back(std::move(p));
  }
  return out;
}

SprayScenario spray_scenario_with(size_t poses, uint64_t seed) {
  SprayScenario s;
  s.seed = seed;
  const double want_s = double(poses - 1) / s.rate_hz;
  const double cycle = s.pass_s + s.turn_s + s.return_s;
  s.passes = std::max(1, int(std::ceil((want_s - 2 * s.rest_s + s.turn_s + s.return_s) / cycle)));
  s.occlusions = std::max(2, int(want_s / 30));
  s.max_duration_s = want_s + 1e-9;
  return s;
}

double distance_to_truth(const SprayScenario& s, const Eigen::Vector3d& p, double t,
                         double window_s) {
  const double step = 1e-3;
  double best = 1e300;
  double best_t = t;
  for (double u = std::max(0.0, t - window_s); u <= t + window_s; u += step) {
    const double d = (spray_truth(s, u).position_mm - p).squaredNorm();
    if (d < best) {
      best = d;
      best_t = u;
    }
  }
  // Refine on the two segments around the best sample.
  for (double u0 : {best_t - step, best_t}) {
    const Eigen::Vector3d a = spray_truth(s, std::max(0.0, u0)).position_mm;
    const Eigen::Vector3d b = spray_truth(s, std::max(0.0, u0 + step)).position_mm;
    const Eigen::Vector3d ab = b - a;
    const double l2 = ab.squaredNorm();
    const double k = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + k * ab - p).squaredNorm());
  }
  return std::sqrt(best);
}

}  // namespace mimic::synthetic
