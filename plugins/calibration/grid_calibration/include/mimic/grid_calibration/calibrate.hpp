// Calibration of a whole rig from a grid capture (thesis §4.2, §5.2.1): per camera a normalised
// DLT (eq. 4.1) decomposed into K, R, t as the start, then one joint bundle adjustment of every
// camera with Brown distortion (bundle_adjustment.hpp); every k-th node held out and evaluated in
// the form of Tables 5.1/5.2 for the thesis' plain DLT, the normalised DLT, OpenCV's
// calibrateCamera (the peer, same detections) and the final model.
#pragma once

#include <string>
#include <vector>

#include "mimic/calibration_grid.hpp"
#include "mimic/grid_calibration/bundle_adjustment.hpp"
#include "mimic/grid_calibration/evaluation.hpp"
#include "mimic/packets/rig_calibration_result.hpp"

namespace mimic::grid_calibration {

// A node a camera did not see, and why ("out of view", "two candidates: ...").
struct NodeSkip {
  int camera = 0;
  int node = 0;  // index into GridCapture::nodes
  std::string reason;
};

struct GridCapture {
  std::string grid_file;  // names the nodes in messages
  std::vector<GridNode> nodes;
  int camera_count = 0;
  int image_width = 0, image_height = 0;
  std::vector<Observation> observations;  // node = index into nodes
  std::vector<NodeSkip> skips;
};

struct CalibrationOptions {
  std::string model = "bundle";  // "bundle" | "dlt" (the thesis' plain DLT, eq. 4.1)
  int holdout_every = 5;         // every k-th node (frames k-1, 2k-1, ...) is kept out; 0 = none
  int min_nodes = 12;            // usable (fitted) nodes per camera
  bool compare_opencv = true;
  BundleOptions bundle;
};

struct ModelEvaluation {
  std::string name;
  bool ok = false;
  ErrorStats holdout;                   // triangulated held-out nodes vs reported positions
  std::vector<EpipolarStats> epipolar;  // held-out nodes
  std::vector<CameraResiduals> fit;     // per camera, on the fitted observations
  std::vector<CameraModel> cameras;
};

struct GridCalibration {
  RigCalibrationResult result;               // what the sink writes
  std::vector<ModelEvaluation> evaluations;  // thesis DLT, normalised DLT, OpenCV, bundle
  std::vector<int> holdout_nodes;            // indices into GridCapture::nodes
  std::vector<Observation> rejected;         // outliers of the adjustment
};

// Throws std::runtime_error naming the grid file, the camera and the nodes when no calibration
// can be made (a camera that sees nothing or fewer than min_nodes, coplanar nodes, a failed fit).
GridCalibration calibrate_grid(const GridCapture& capture, const CalibrationOptions& options);

// "3, 7-12, 40" from sorted integers: compact node lists for reports.
std::string format_ranges(std::vector<int> values);

}  // namespace mimic::grid_calibration
