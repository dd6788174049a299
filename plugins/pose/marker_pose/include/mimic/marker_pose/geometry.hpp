// Plain data shared by the steps of the marker pose: the rigid pose, the marker and the cameras
// reduced to what identification, verification and refinement compute with.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <utility>
#include <vector>

#include "mimic/geometry/camera.hpp"
#include "mimic/marker_model.hpp"
#include "mimic/packets/candidates.hpp"

namespace mimic::marker_pose {

// x_world = R x_marker + t (mm); world is the robot base frame.
struct RigidPose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

// The rotation angle between two orientations (shortest path, degrees, 0..180; thesis Table 5.6),
// via core's rotation_angle_between (no acos of a trace near 1).
double orientation_error_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);
double rotation_angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// The marker as the steps use it: LED positions, emission axes, colours, pair distances and which
// blob colours an LED can be read as (its own, plus READ_AS of a confusable TRUE:READ_AS pair).
struct MarkerGeometry {
  std::vector<Eigen::Vector3d> position_mm;  // marker frame
  std::vector<Eigen::Vector3d> normal;       // unit emission axis (radial, §4.3.1.1)
  std::vector<int> colour;
  std::vector<int> id;          // the marker file's LED ids, for messages
  Eigen::MatrixXd distance_mm;  // |p_i - p_j|
  double radius_mm = 0.0;
  double emission_half_angle_deg = 90.0;
  int colours = 0;
  std::vector<std::pair<int, int>> confusable;  // (true colour, read as)

  static MarkerGeometry from(const MarkerModel& model,
                             std::vector<std::pair<int, int>> confusable = {});
  int size() const { return static_cast<int>(position_mm.size()); }
  // Can LED `led` appear as a blob of colour `blob_colour`?
  bool blob_compatible(int led, int blob_colour) const;
  // Can LED `led` be this 3D candidate (its colour or its alternative colour)?
  bool candidate_compatible(int led, const Candidate& c) const {
    return c.colour == colour[led] || (c.alt_colour >= 0 && c.alt_colour == colour[led]);
  }
};

// A camera reduced to the pinhole after undistortion: the reprojection residual of thesis-style
// refinement lives in undistorted normalised coordinates scaled by the focal lengths (px).
struct PinholeCamera {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // camera_from_world
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre_world_mm = Eigen::Vector3d::Zero();
  double fx = 1.0, fy = 1.0, cx = 0.0, cy = 0.0;
  int width = 0, height = 0;

  static PinholeCamera from(const CameraModel& cam);
  // (fx x/z, fy y/z) of a world point; false when behind the camera.
  bool focal_project(const Eigen::Vector3d& world_mm, Eigen::Vector2d* focal_xy) const;
  // Is the undistorted image position of focal_xy inside the image, `border_px` from its edges?
  bool inside(const Eigen::Vector2d& focal_xy, double border_px) const;
};

std::vector<PinholeCamera> pinhole_cameras(std::span<const CameraModel> cameras);

}  // namespace mimic::marker_pose
