// Ground truth of a rendered frame (synthetic rig): where every LED of the marker is in
// every camera, and whether it was drawn. Detectors and pose stages are scored against it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mimic/packet.hpp"

namespace mimic {

struct LedTruthPoint {
  int led_id = 0;     // MarkerLed::id
  int led_index = 0;  // index into MarkerModel::leds
  int colour = 0;     // true colour, index into MarkerModel::colours
  // project(camera, R * x_marker + p) at mid-exposure, distortion applied, x_marker the LED's
  // position in the marker file (or where the synthetic rig's build tolerance,
  // led_position_error_mm, really put it); valid when
  // `projected` (in front of the camera), even when the LED is not visible.
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  bool projected = false;
  bool lit = true;        // false when the scenario switched this LED off (colour calibration)
  bool facing = false;    // inside its emission cone and not hidden by the marker body
  bool occluded = false;  // an occlusion interval hides the marker from this camera
  bool in_image = false;  // the spot centre lies inside the image
  // lit && facing && !occluded && in_image, at mid-exposure: inside the marker file's emission
  // half-angle (the housing rim dims an LED over the degree around the cone's edge, to half at
  // the edge itself).
  bool visible = false;
  bool drawn = false;  // any light of this LED reached the image (visible, or dimmed at the rim)
  bool overlapping = false;        // another visible spot is closer than 2.5 (sigma_a + sigma_b)
  bool crosstalk = false;          // yellow rendered with its red chip dominating (reads as red)
  double viewing_angle_deg = 0.0;  // between the LED axis and the direction to the camera
  double distance_mm = 0.0;        // LED to camera centre
  double sigma_px = 0.0;           // PSF standard deviation of the spot
  double peak_dn = 0.0;     // noise-free peak value of the brightest channel, before clipping
  double nearest_px = 0.0;  // distance to the nearest other visible spot (inf when none)
};

struct LedTruth {
  int64_t frame = 0;
  double t_s = 0.0;  // trigger instant, as the FrameSet
  // cameras[c][i]: camera c, LED i (index into MarkerModel::leds).
  std::vector<std::vector<LedTruthPoint>> cameras;
};
MIMIC_PACKET_TYPE(LedTruth, "led_truth");

}  // namespace mimic
