#include "mimic/marker_pose/synthetic_blobs.hpp"

#include <cmath>

namespace mimic::marker_pose {

BlobSet synthetic_blobs(const RigCalibration& rig, const MarkerModel& marker,
                        const Eigen::Quaterniond& orientation, const Eigen::Vector3d& position_mm,
                        const SyntheticBlobOptions& options, std::mt19937& rng,
                        std::vector<std::vector<int>>* blob_led) {
  BlobSet set;
  set.cameras.resize(rig.cameras.size());
  if (blob_led) blob_led->assign(rig.cameras.size(), {});
  std::normal_distribution<double> noise(0.0, options.noise_px);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double cos_cone = std::cos(marker.emission_half_angle_deg * M_PI / 180.0);
  const Eigen::Matrix3d R = orientation.toRotationMatrix();
  for (size_t c = 0; c < rig.cameras.size(); ++c) {
    const CameraModel& cam = rig.cameras[c];
    const Eigen::Vector3d centre = cam.centre_world_mm();
    for (size_t i = 0; i < marker.leds.size(); ++i) {
      const Eigen::Vector3d w = R * marker.leds[i].position_mm + position_mm;
      const Eigen::Vector3d n = R * marker.normal(i);
      if (n.dot((centre - w).normalized()) < cos_cone) continue;
      const auto p = project(cam, w);
      if (!p) continue;
      Blob b;
      b.u_px = p->x() + noise(rng);
      b.v_px = p->y() + noise(rng);
      if (b.u_px < 0 || b.v_px < 0 || b.u_px > cam.width - 1 || b.v_px > cam.height - 1) continue;
      b.colour = marker.leds[i].colour;
      if (b.colour == options.yellow && options.red >= 0 && u01(rng) < options.crosstalk)
        b.colour = options.red;
      b.area_px = 12;
      b.peak = 200;
      set.cameras[c].blobs.push_back(b);
      if (blob_led) (*blob_led)[c].push_back(static_cast<int>(i));
    }
  }
  return set;
}

}  // namespace mimic::marker_pose
