// The thesis' identification (§4.3.1.5-4.3.1.6), kept as `method: thesis` for comparison:
//
// 1. Sphere search (§4.3.1.5, Table 4.2): over conflict-free candidate sets, fit the algebraic
//    sphere (eq. 4.8-4.9) and keep the set whose radius matches the marker's within
//    `radius_tol_mm` and whose every point lies within `shell_tol_mm` of the shell, largest sets
//    first, down to `min_leds`. At most `max_fits` fits (and 40 x max_fits search nodes) per
//    frame. When the cap is hit, a known-radius consensus (not in the thesis) picks the centre of
//    radius R through a candidate triple with most candidates on its shell, and the search runs
//    once more on those alone (O(n^4), n <= max_candidates).
// 2. Stars (§4.3.1.6): the neighbour matrix from the known LED spacing; a complete star (or, with
//    `partial_stars`, a point with two neighbours) matched by colour to a model star gives a
//    Kabsch hypothesis (eq. 4.11), propagated to every other point; the hypothesis with most
//    identified LEDs wins, and a different rotation with as many is an ambiguity.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "mimic/marker_pose/geometry.hpp"
#include "mimic/packets/candidates.hpp"

namespace mimic::marker_pose {

enum class LostReason : uint8_t;

struct ThesisOptions {
  bool partial_stars = true;
  int min_leds = 4;
  double radius_tol_mm = 4.0;
  double shell_tol_mm = 4.0;
  double spacing_tol_mm = 5.0;
  double ident_tol_mm = 6.0;
  int max_candidates = 40;
  int max_fits = 3000;
  double visibility_margin_deg = 15.0;
};

struct ThesisIdentification {
  bool ok = false;
  LostReason reason{};
  std::string detail;       // why not, in words
  std::vector<int> led_of;  // per candidate of the set: LED index or -1
  RigidPose kabsch_pose;    // rigid fit of the identified LEDs
  Eigen::Vector3d sphere_centre_mm = Eigen::Vector3d::Zero();  // of the identified LEDs
  bool sphere_ok = false;
  int fits = 0, hypotheses = 0;
};

// `neighbours[i]`: neighbour LED indices of LED i; `spacing_mm`: the mean neighbour distance.
ThesisIdentification identify_thesis(const CandidateSet& set, const MarkerGeometry& marker,
                                     const std::vector<std::vector<int>>& neighbours,
                                     double spacing_mm, std::span<const PinholeCamera> cameras,
                                     const ThesisOptions& options);

}  // namespace mimic::marker_pose
