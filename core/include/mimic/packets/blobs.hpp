// Luminous clusters found in each image (thesis §4.3.1.3).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mimic/packet.hpp"

namespace mimic {

constexpr int kUnknownColour = -1;

struct Blob {
  double u_px = 0.0;  // intensity-weighted centroid, pixel centres at integer coordinates
  double v_px = 0.0;
  int area_px = 0;
  int peak = 0;                 // brightest pixel value (0..255)
  double intensity = 0.0;       // summed brightness over the cluster
  double hue_deg = 0.0;         // mean hue, eq. 4.4, in [0, 360)
  int colour = kUnknownColour;  // index into MarkerModel::colours, or kUnknownColour
};

struct CameraBlobs {
  std::vector<Blob> blobs;
  bool ok = true;
  std::string status;  // why the frame gave no blobs (lost frame, saturated, cluster cap hit)
};

struct BlobSet {
  int64_t frame = 0;
  double t_s = 0.0;
  std::vector<CameraBlobs> cameras;
};
// A live source may drop these under load: the next frame's supersede them.
MIMIC_DROPPABLE_PACKET_TYPE(BlobSet, "blobs");

}  // namespace mimic
