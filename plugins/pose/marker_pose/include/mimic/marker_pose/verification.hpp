// Verifying a pose hypothesis against every blob of every camera: each LED is predicted visible,
// possible or hidden (emission cone and marker body), predicted-visible LEDs are looked up near
// their projections, and the hypothesis is scored by the blobs it explains minus the LEDs it
// predicts but nobody saw. The same test guards identification from scratch and every tracked
// frame.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "mimic/geometry/camera.hpp"
#include "mimic/marker_pose/geometry.hpp"
#include "mimic/packets/candidates.hpp"

namespace mimic::marker_pose {

struct ImageBlob {
  Eigen::Vector2d focal_xy = Eigen::Vector2d::Zero();  // undistorted, (fx x, fy y), px
  int colour = -1;
  int blob = -1;  // index into CandidateSet::images[camera].blobs
};

struct CameraImage {
  bool usable = false;    // the camera's blobs were used this frame
  bool complete = false;  // every blob of the frame is here (an LED not found counts as missed)
  std::vector<ImageBlob> blobs;
};

// The usable blobs (finite, inside the image, colour known) of every camera. Without
// CandidateSet::images, the candidates' views are the blobs and no camera is complete.
std::vector<CameraImage> image_blobs(const CandidateSet& set, std::span<const CameraModel> cameras);

enum class Visibility { hidden, possible, visible };

struct VisibilityOptions {
  double visibility_margin_deg = 15.0;  // beyond the half-angle by this: hidden (never observed)
  double miss_margin_deg = 5.0;         // inside the half-angle by this: visible (must be seen)
  double border_px = 8.0;               // projections nearer the image edge are only possible
};

// The emission cone (angle between the LED axis and the line to the camera) and the marker body:
// the LEDs sit on a convex body, so an LED facing away from the camera (beyond 90 deg) is hidden.
Visibility led_visibility(const Eigen::Vector3d& led_world_mm, const Eigen::Vector3d& normal_world,
                          const Eigen::Vector3d& camera_centre_mm, double half_angle_deg,
                          const VisibilityOptions& options);

struct ViewMatch {
  int camera = 0;
  int led = 0;
  int blob = 0;  // index into CameraImage::blobs
  double error_px = 0.0;
};

struct Verification {
  int explained = 0;  // (camera, LED) views with a compatible blob within the gate
  int missed = 0;     // views predicted visible in a complete camera with no blob there
  int stray = 0;      // blobs inside the marker's image disc that no LED explains (a
                      // mirror image, a wrong rotation: the marker would hide or explain them)
  int predicted = 0;  // views predicted visible
  int leds = 0;       // distinct LEDs explained
  int multi_view_leds = 0;  // LEDs explained in two or more cameras
  std::vector<ViewMatch> matches;
  int inconsistent() const { return missed + stray; }
  double score(double miss_weight) const { return explained - miss_weight * inconsistent(); }
};

struct VerifyOptions {
  VisibilityOptions visibility;
  double gate_px = 4.0;      // a blob this near a predicted LED (and of its colour) explains it
  double miss_weight = 1.0;  // a missed view costs this many explained views
};

// Projects every LED into every usable camera at `pose` and associates blobs one to one (nearest
// first) with the LEDs predicted visible or possible. In a complete camera, a predicted-visible
// LED with no blob is missed, and an unexplained blob inside the disc the marker's sphere covers
// in the image (its radius shrunk by `gate_px`) is stray.
Verification verify_pose(const RigidPose& pose, const MarkerGeometry& marker,
                         std::span<const PinholeCamera> cameras,
                         std::span<const CameraImage> images, const VerifyOptions& options);

}  // namespace mimic::marker_pose
