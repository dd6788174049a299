// Six-DoF marker pose from 3D LED candidates (thesis §4.3.1.5-4.3.1.6) and a refinement on the
// image observations (issue 4, point 4).
//
// 1. Sphere search (§4.3.1.5, Table 4.2): over conflict-free candidate sets (two candidates that
//    share a blob cannot both be LEDs), fit the algebraic sphere (eq. 4.8-4.9) and keep the set
//    whose radius matches the marker's within `radius_tol_mm` and whose every point lies within
//    `shell_tol_mm` of the shell. Sets are tried largest first; if none is good at size k,
//    every set of size k-1 is tried (one more point dropped), down to `min_leds`. Cap: at most
//    `max_candidates` candidates enter (lowest residuals) and at most `max_fits` sphere fits
//    run per frame (and at most 40 x max_fits search nodes). When the cap is hit (many ghost
//    candidates: four cameras, noise), a known-radius consensus runs (not in the thesis): each
//    conflict-free triple gives the two centres of radius R through it, the centre with most
//    candidates on its shell keeps those, and the search runs once more on them alone
//    (O(n^4) distance checks, n <= max_candidates = 40 by default: ~1 ms worst case). If that
//    fails too the frame is lost with the reason, so a noise storm costs bounded time.
// 2. Neighbour matrix from the known LED spacing (the model's neighbour distance, within
//    `spacing_tol_mm`). Seeds: a complete star (a point with three neighbours whose colours
//    match a model star, §4.3.1.6), and, when `partial_stars`, a point with two neighbours (not
//    in the thesis). Every colour-compatible assignment of a seed to the model gives a rigid
//    hypothesis (Kabsch, eq. 4.11) which predicts every other LED; the observed points are
//    assigned to the predicted LEDs (propagation), impossible identifications (an LED observed
//    by a camera it faces away from, beyond its emission cone + margin) are removed, and the
//    hypothesis with the most identified LEDs wins. A different rotation with as many LEDs is a
//    doubt: the frame is lost ("ambiguous identification"), never a confident wrong pose.
// 3. Thesis output: position = sphere centre of the identified LEDs, orientation = Kabsch of the
//    stand-by positions onto them. With `refine`: Levenberg-Marquardt over (R, t) minimising the
//    Huber-weighted reprojection error of every identified LED in every camera that saw it
//    (analytic Jacobians, undistorted normalised coordinates scaled by the focal lengths), started
//    from the thesis solution; views beyond `outlier_px` are dropped and the solve repeated; an
//    RMS above `max_rms_px` is lost.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "mimic/geometry/camera.hpp"
#include "mimic/marker_model.hpp"
#include "mimic/packets/candidates.hpp"
#include "mimic/packets/pose.hpp"

namespace mimic::pose {

struct PoseConfig {
  bool refine = true;
  bool partial_stars = true;  // false: the thesis' complete star only
  int min_leds = 4;
  double radius_tol_mm = 4.0;
  double shell_tol_mm = 4.0;
  double spacing_tol_mm = 5.0;
  double ident_tol_mm = 6.0;  // an observed point within this of a predicted LED is that LED
  int max_candidates = 40;
  int max_fits = 3000;
  double visibility_margin_deg = 15.0;
  double huber_px = 1.0;
  double outlier_px = 4.0;
  double max_rms_px = 2.0;
  int max_iterations = 15;
};

struct PoseDebug {
  int fits = 0;             // sphere fits run
  int hypotheses = 0;       // identification hypotheses scored
  std::vector<int> led_of;  // per candidate: index into MarkerModel::leds, -1 unidentified
  Eigen::Vector3d sphere_centre_mm = Eigen::Vector3d::Zero();
  double sphere_radius_mm = 0.0;
};

class PoseEstimator {
 public:
  // Throws std::runtime_error when the marker has fewer than four LEDs or no neighbour spacing.
  PoseEstimator(MarkerModel marker, std::vector<CameraModel> cameras, PoseConfig config);
  MarkerPose estimate(const CandidateSet& candidates, PoseDebug* debug = nullptr) const;

  const PoseConfig& config() const { return config_; }

 private:
  MarkerModel marker_;
  std::vector<CameraModel> cameras_;
  std::vector<Eigen::Vector3d> camera_centres_;
  PoseConfig config_;
  double spacing_mm_ = 0.0;
  std::vector<std::vector<int>> neighbours_;  // per LED index: neighbour LED indices
};

// The rotation angle between two orientations (shortest path, degrees), thesis Table 5.6.
double orientation_error_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace mimic::pose
