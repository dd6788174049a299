// The one lit LED of a calibration image (thesis §4.2: one LED, one known position, per capture).
// Colour, grey and raw Bayer images alike: the image is summed over 2 x 2 cells first, which
// gives every Bayer cell one R, two G and one B sample (a colour-neutral brightness at the cell
// centre) and turns a hot pixel into a flat 2 x 2 patch that the area gate drops.
#pragma once

#include <Eigen/Core>
#include <string>

#include "mimic/packets/frames.hpp"

namespace mimic::grid_calibration {

struct SpotOptions {
  // Above the background (median of the 2 x 2 sums) by max(threshold_dn, 6 noise sigmas).
  double threshold_dn = 24.0;
  int min_area_px = 6;      // 2 x 2-sum pixels; a hot pixel gives exactly 4
  int max_area_px = 20000;  // larger: a lamp or a flooded image, not the LED
  // A second spot with at least this share of the brightest one's light: two candidates, the
  // node is skipped (a reflection that strong cannot be told from the LED).
  double ambiguity_ratio = 0.2;
  int border_px = 2;  // a spot touching the image border is clipped: skipped as out of view
};

enum class SpotStatus { found, none, ambiguous, at_border, flooded };
const char* to_string(SpotStatus s);

struct Spot {
  SpotStatus status = SpotStatus::none;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // light-weighted centroid, OpenCV pixel centres
  double flux = 0.0;                                // summed brightness above the background
  int candidates = 0;                               // spots that passed the area gate
  std::string detail;                               // for skip reports
};

Spot find_single_spot(const Image& image, const SpotOptions& options = {});

}  // namespace mimic::grid_calibration
