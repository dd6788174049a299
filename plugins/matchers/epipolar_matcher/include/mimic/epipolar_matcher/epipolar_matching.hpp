// Stereo / N-view cluster matching (thesis §4.3.1.4, Fig. 4.12): for every camera pair, blobs of
// compatible colour whose symmetric distance to each other's epipolar line is under a threshold
// become 3D candidates; every ambiguous match is kept for the pose stage to resolve. With N > 2
// cameras each pair match is extended by every other camera whose blob reprojects close to it and
// re-triangulated with all its views.
//
// Matcher::match runs the steps below in order; each is a function on plain data:
//   usable_observations -> (pairs under the epipolar limit) triangulate_views -> extend_views
//   -> keep_largest_view_sets -> cap_candidates.
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "mimic/geometry/camera.hpp"
#include "mimic/marker_model.hpp"
#include "mimic/packets/blobs.hpp"
#include "mimic/packets/candidates.hpp"

namespace mimic::epipolar {

// (true colour, colour it may be read as): yellow read as red is (yellow, red).
using Confusions = std::vector<std::pair<int, int>>;

struct MatcherConfig {
  double threshold_px = 2.0;  // epipolar distance and reprojection residual limit (undistorted px)
  Confusions confusable;
  int max_blobs_per_camera = 200;  // more: the camera's blobs are ignored for this frame
  int max_candidates = 400;        // more: the worst residuals are dropped
};

// Colour of a match between blob colours a and b, and the alternative colour (-1: none); false
// when the colours cannot belong to one LED.
bool compatible(const Confusions& confusable, int a, int b, int* colour, int* alt_colour);

// One blob that can take part in a match.
struct Observation {
  int blob = 0;  // index into the camera's blobs
  int colour = 0;
  Eigen::Vector2d pixel_px;    // as detected (distorted)
  Eigen::Vector2d ideal_px;    // undistorted, through K
  Eigen::Vector2d normalised;  // undistorted, K^-1 applied
};

struct View {
  int camera = 0;
  const Observation* obs = nullptr;
};

// The blobs of one camera that can be matched: a finite centroid inside the image (or any, when the
// model has no size) and a known colour. Appends a sentence to `notes` when the camera gave no
// frame, has more than `max_blobs` blobs (then none is used), or had blobs dropped as unusable.
std::vector<Observation> usable_observations(const CameraBlobs& blobs, const CameraModel& camera,
                                             int camera_index, int max_blobs,
                                             std::vector<std::string>* notes);

struct ViewsPoint {
  bool ok = false;  // false: degenerate, behind a camera, or rms above the threshold
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  double rms_px = 0.0;  // reprojection residual over the views (undistorted px)
};

// Linear triangulation of the views (at most 16), checked against `threshold_px`.
ViewsPoint triangulate_views(const std::vector<CameraModel>& cameras,
                             const std::vector<View>& views, double threshold_px);

// `views` plus, for every other camera that sees X in front of it, its compatible observation
// (colour or alt_colour) nearest to X's projection, if nearer than 2 x threshold_px; by camera.
std::vector<View> extend_views(const std::vector<CameraModel>& cameras,
                               const std::vector<std::vector<Observation>>& obs,
                               const std::vector<View>& views, const Eigen::Vector3d& X, int colour,
                               int alt_colour, const MatcherConfig& config);

// A candidate with its view set as (camera, blob) pairs, sorted.
struct KeyedCandidate {
  Candidate candidate;
  std::vector<std::pair<int, int>> key;
};

// The same LED found from several pairs: one candidate per view set, and none whose view set is a
// strict subset of another's (a pair match that a third camera extended). Keeps view-set order.
std::vector<Candidate> keep_largest_view_sets(std::vector<KeyedCandidate> found);

// At most `max_candidates`, the lowest residuals first (stable); false when some were dropped.
bool cap_candidates(std::vector<Candidate>* candidates, int max_candidates);

class Matcher {
 public:
  // Throws std::runtime_error when fewer than two cameras are given or a pair of cameras has no
  // fundamental matrix (rank-deficient projection, shared centre).
  Matcher(std::vector<CameraModel> cameras, MatcherConfig config);

  CandidateSet match(const BlobSet& blobs) const;

  bool compatible(int a, int b, int* colour, int* alt_colour) const {
    return epipolar::compatible(config_.confusable, a, b, colour, alt_colour);
  }

  const std::vector<CameraModel>& cameras() const { return cameras_; }

 private:
  // The candidate of views (a pair, or a pair extended by further cameras), or nothing.
  bool candidate_of(const std::vector<std::vector<Observation>>& obs, std::vector<View> views,
                    int colour, int alt_colour, KeyedCandidate* out) const;

  std::vector<CameraModel> cameras_;
  MatcherConfig config_;
  std::vector<std::vector<Eigen::Matrix3d>> F_;  // F_[i][j]: p_j^T F p_i = 0 (undistorted px)
};

}  // namespace mimic::epipolar
