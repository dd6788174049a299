// Stereo correspondences: 3D candidates for LED positions (thesis §4.3.1.4, Fig. 4.12). Ambiguous
// matches are all kept; the pose stage decides.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mimic/packet.hpp"
#include "mimic/packets/blobs.hpp"

namespace mimic {

struct BlobRef {
  int camera = 0;
  int blob = 0;  // index into BlobSet::cameras[camera].blobs
  // The blob's centroid (distorted image, px), copied so that the pose stage can refine against
  // the observations without the blob packet.
  double u_px = 0.0, v_px = 0.0;
};

struct Candidate {
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();  // robot base frame
  int colour = -1;
  // A second colour the LED may have: a red-red match can be a yellow LED whose red chip
  // dominated in both images (the configurable confusable pair, thesis Table 5.3). -1: none.
  int alt_colour = -1;
  std::vector<BlobRef>
      views;  // sorted by camera  // every blob that was triangulated into this point
  double residual_px = 0.0;  // RMS reprojection residual over the views
};

struct CandidateSet {
  int64_t frame = 0;
  double t_s = 0.0;
  std::vector<Candidate> candidates;
  // The blobs the candidates were matched from, per camera, indexed as BlobRef::blob, matched or
  // not: the pose stage verifies identifications against every blob and uses LEDs seen by one
  // camera only. A camera whose blobs were not used this frame (no frame, noise storm) has
  // ok = false. Empty when the producer does not carry blobs.
  std::vector<CameraBlobs> images;
  // Why the set is empty or partial ("camera 1: 3 blobs with NaN centroid dropped"); empty when
  // nothing was unusual.
  std::string status;
};
// A live source may drop these under load: the next frame's supersede them.
MIMIC_DROPPABLE_PACKET_TYPE(CandidateSet, "candidates");

}  // namespace mimic
