// Identification hypotheses from the marker model (not in the thesis, which fits a sphere first,
// §4.3.1.5): three 3D candidates whose colours and pairwise distances match three LEDs of the
// marker give a rigid transform. Every such match is a hypothesis; verification decides.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mimic/marker_pose/geometry.hpp"
#include "mimic/marker_pose/verification.hpp"
#include "mimic/packets/candidates.hpp"

namespace mimic::marker_pose {

// Candidates entering identification: finite, seen by a camera, lowest residual first, at most
// `max_candidates` (indices into set.candidates).
std::vector<int> select_candidates(const CandidateSet& set, int max_candidates);

// Per selected candidate, a bit per other selected candidate with which it shares a blob (two
// such candidates cannot both be LEDs, Fig. 4.12). At most 64 candidates.
std::vector<uint64_t> conflict_masks(const CandidateSet& set, std::span<const int> selected);

struct Hypothesis {
  RigidPose pose;
  std::array<int, 3> points{};  // positions in `selected`
  std::array<int, 3> leds{};
};

struct HypothesisOptions {
  double distance_tol_mm = 3.0;  // |candidate distance - LED distance| of a matching pair
  int max_hypotheses = 4000;     // more: stop generating (the frame's hypotheses are `capped`)
  VisibilityOptions visibility;  // the seed LEDs must be possible in every camera that saw them
};

struct HypothesisSet {
  std::vector<Hypothesis> items;
  bool capped = false;
};

// Every colour-consistent, conflict-free triple of candidates matched to an LED triple of equal
// side lengths, with the transform that maps the LEDs onto the candidates (the orthonormal triad
// of the triangle; refitted later on all identified LEDs).
HypothesisSet triple_hypotheses(const MarkerGeometry& marker, const CandidateSet& set,
                                std::span<const int> selected, std::span<const uint64_t> conflicts,
                                std::span<const PinholeCamera> cameras,
                                const HypothesisOptions& options);

// The rigid transform taking three marker points onto three observed points exactly along the
// first side, in the plane of the triangle (the triad method).
RigidPose triad_transform(const std::array<Eigen::Vector3d, 3>& marker_mm,
                          const std::array<Eigen::Vector3d, 3>& world_mm);

// Per selected candidate the LED it is at `pose` (nearest predicted LED of a compatible colour
// within `tol_mm`, one candidate per LED), or -1.
std::vector<int> assign_candidates(const RigidPose& pose, const MarkerGeometry& marker,
                                   const CandidateSet& set, std::span<const int> selected,
                                   double tol_mm);

// Two LEDs the marker's colours cannot tell apart: a rotation of the marker other than the
// identity maps every LED onto an LED of the same colour, so no observation can decide between
// the two poses. Returns the first LED (by index) and its image, or {-1, -1} when the colouring
// is unambiguous.
std::array<int, 2> indistinguishable_leds(const MarkerGeometry& marker);

}  // namespace mimic::marker_pose
