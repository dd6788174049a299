// Stereo correspondences: 3D candidates for LED positions (thesis §4.3.1.4, Fig. 4.12). Ambiguous
// matches are all kept; the pose stage decides.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mimic/packet.hpp"

namespace mimic {

struct BlobRef {
  int camera = 0;
  int blob = 0;  // index into BlobSet::cameras[camera].blobs
};

struct Candidate {
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();  // robot base frame
  int colour = -1;
  std::vector<BlobRef> views;  // every blob that was triangulated into this point
  double residual_px = 0.0;    // RMS reprojection residual over the views
};

struct CandidateSet {
  int64_t frame = 0;
  double t_s = 0.0;
  std::vector<Candidate> candidates;
};
MIMIC_PACKET_TYPE(CandidateSet, "candidates");

}  // namespace mimic
