// Stereo / N-view cluster matching (thesis §4.3.1.4, Fig. 4.12): for every camera pair, blobs of
// compatible colour whose symmetric distance to each other's epipolar line is under a threshold
// become 3D candidates; every ambiguous match is kept for the pose stage to resolve. With N > 2
// cameras each pair match is extended by every other camera whose blob reprojects close to it and
// re-triangulated with all its views.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "mimic/geometry/camera.hpp"
#include "mimic/packets/blobs.hpp"
#include "mimic/packets/candidates.hpp"

namespace mimic::epipolar {

struct MatcherConfig {
  double threshold_px = 2.0;  // epipolar distance and reprojection residual limit (undistorted px)
  // (true colour, colour it may be read as): yellow read as red is (yellow, red).
  std::vector<std::pair<int, int>> confusable;
  int max_blobs_per_camera = 200;  // more: the camera's blobs are ignored for this frame
  int max_candidates = 400;        // more: the worst residuals are dropped
};

class Matcher {
 public:
  // Throws std::runtime_error when fewer than two cameras are given or a pair of cameras has no
  // fundamental matrix (rank-deficient projection, shared centre).
  Matcher(std::vector<CameraModel> cameras, MatcherConfig config);

  CandidateSet match(const BlobSet& blobs) const;

  // Colour of a match between blob colours a and b, and the alternative colour; false when the
  // colours cannot belong to one LED.
  bool compatible(int a, int b, int* colour, int* alt_colour) const;

  const std::vector<CameraModel>& cameras() const { return cameras_; }

 private:
  std::vector<CameraModel> cameras_;
  MatcherConfig config_;
  std::vector<std::vector<Eigen::Matrix3d>> F_;  // F_[i][j]: p_j^T F p_i = 0 (undistorted px)
};

}  // namespace mimic::epipolar
