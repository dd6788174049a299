#include "mimic/marker_pose/geometry.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "mimic/geometry/quaternion_interp.hpp"

namespace mimic::marker_pose {

double orientation_error_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return rotation_angle_between(a, b) * 180.0 / M_PI;
}

double rotation_angle_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return orientation_error_deg(Eigen::Quaterniond(a), Eigen::Quaterniond(b));
}

MarkerGeometry MarkerGeometry::from(const MarkerModel& model,
                                    std::vector<std::pair<int, int>> confusable) {
  MarkerGeometry g;
  const int n = static_cast<int>(model.leds.size());
  for (int i = 0; i < n; ++i) {
    g.position_mm.push_back(model.leds[i].position_mm);
    g.normal.push_back(model.normal(i));
    g.colour.push_back(model.leds[i].colour);
    g.id.push_back(model.leds[i].id);
  }
  g.distance_mm.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g.distance_mm(i, j) = (g.position_mm[i] - g.position_mm[j]).norm();
  g.radius_mm = model.radius_mm;
  g.emission_half_angle_deg = model.emission_half_angle_deg;
  g.colours = static_cast<int>(model.colours.size());
  g.confusable = std::move(confusable);
  return g;
}

bool MarkerGeometry::blob_compatible(int led, int blob_colour) const {
  if (blob_colour == colour[led]) return true;
  for (const auto& [truth, read_as] : confusable)
    if (truth == colour[led] && read_as == blob_colour) return true;
  return false;
}

PinholeCamera PinholeCamera::from(const CameraModel& cam) {
  PinholeCamera p;
  p.R = cam.R;
  p.t = cam.t;
  p.centre_world_mm = cam.centre_world_mm();
  p.fx = cam.K(0, 0);
  p.fy = cam.K(1, 1);
  p.cx = cam.K(0, 2);
  p.cy = cam.K(1, 2);
  p.width = cam.width;
  p.height = cam.height;
  return p;
}

bool PinholeCamera::focal_project(const Eigen::Vector3d& world_mm,
                                  Eigen::Vector2d* focal_xy) const {
  const Eigen::Vector3d X = R * world_mm + t;
  if (X.z() <= 1e-9) return false;
  *focal_xy = Eigen::Vector2d(fx * X.x() / X.z(), fy * X.y() / X.z());
  return true;
}

bool PinholeCamera::inside(const Eigen::Vector2d& focal_xy, double border_px) const {
  if (width <= 0 || height <= 0) return true;
  const double u = focal_xy.x() + cx, v = focal_xy.y() + cy;
  return u >= border_px && v >= border_px && u <= width - 1 - border_px &&
         v <= height - 1 - border_px;
}

std::vector<PinholeCamera> pinhole_cameras(std::span<const CameraModel> cameras) {
  std::vector<PinholeCamera> out;
  for (const auto& c : cameras) out.push_back(PinholeCamera::from(c));
  return out;
}

}  // namespace mimic::marker_pose
