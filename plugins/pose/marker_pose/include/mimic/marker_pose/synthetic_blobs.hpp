// Ideal blobs of a marker pose for tests and benchmarks (before the synthetic rig renders
// images): every LED inside its emission cone and inside the image of a camera becomes a blob at
// project() of its position plus Gaussian noise. Not used by the stage.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "mimic/marker_model.hpp"
#include "mimic/packets/blobs.hpp"
#include "mimic/rig_calibration.hpp"

namespace mimic::marker_pose {

struct SyntheticBlobOptions {
  double noise_px = 0.1;      // centroid noise, standard deviation per axis
  double crosstalk = 0.0;     // probability that a yellow LED reads as red, per camera
  int yellow = -1, red = -1;  // colour indices for the crosstalk
};

// blob_led (optional): per camera, per blob, the LED index it came from.
BlobSet synthetic_blobs(const RigCalibration& rig, const MarkerModel& marker,
                        const Eigen::Quaterniond& orientation, const Eigen::Vector3d& position_mm,
                        const SyntheticBlobOptions& options, std::mt19937& rng,
                        std::vector<std::vector<int>>* blob_led = nullptr);

}  // namespace mimic::marker_pose
