#include "mimic/marker_pose/refinement.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "mimic/geometry/rotation.hpp"

namespace mimic::marker_pose {

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double th = w.norm();
  if (th < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

std::vector<ReprojectionObservation> observations_of(const Verification& v,
                                                     const MarkerGeometry& marker,
                                                     std::span<const CameraImage> images) {
  std::vector<ReprojectionObservation> obs;
  obs.reserve(v.matches.size());
  for (const ViewMatch& m : v.matches)
    obs.push_back(
        {marker.position_mm[m.led], m.camera, images[m.camera].blobs[m.blob].focal_xy, m.led});
  return obs;
}

ReprojectionCost::ReprojectionCost(std::span<const PinholeCamera> cameras, double huber_px)
    : cameras_(cameras), huber_px_(huber_px) {}

Eigen::Vector2d ReprojectionCost::residual(const RigidPose& pose, const ReprojectionObservation& o,
                                           Eigen::Matrix<double, 2, 6>* J) const {
  const PinholeCamera& cam = cameras_[o.camera];
  const Eigen::Vector3d xw_rot = pose.R * o.x_marker_mm;
  const Eigen::Vector3d Xc = cam.R * (xw_rot + pose.t) + cam.t;
  const double iz = 1.0 / Xc.z();
  const Eigen::Vector2d r(cam.fx * Xc.x() * iz - o.focal_xy.x(),
                          cam.fy * Xc.y() * iz - o.focal_xy.y());
  if (J) {
    Eigen::Matrix<double, 2, 3> dpi;
    dpi << cam.fx * iz, 0, -cam.fx * Xc.x() * iz * iz, 0, cam.fy * iz, -cam.fy * Xc.y() * iz * iz;
    const Eigen::Matrix<double, 2, 3> Jw = dpi * cam.R;  // d r / d x_world
    J->leftCols<3>() = -Jw * skew(xw_rot);               // d (exp(w) R x) / d w = -[R x]x
    J->rightCols<3>() = Jw;
  }
  return r;
}

double ReprojectionCost::cost(const RigidPose& pose,
                              std::span<const ReprojectionObservation> obs) const {
  const double d = huber_px_;
  double c = 0.0;
  for (const auto& o : obs) {
    const double e = residual(pose, o).norm();
    c += e <= d ? e * e : 2.0 * d * e - d * d;
  }
  return c;
}

void ReprojectionCost::normal_equations(const RigidPose& pose,
                                        std::span<const ReprojectionObservation> obs,
                                        Eigen::Matrix<double, 6, 6>* H,
                                        Eigen::Matrix<double, 6, 1>* g) const {
  H->setZero();
  g->setZero();
  for (const auto& o : obs) {
    Eigen::Matrix<double, 2, 6> J;
    const Eigen::Vector2d r = residual(pose, o, &J);
    const double e = r.norm();
    const double w = e <= huber_px_ ? 1.0 : huber_px_ / e;  // IRLS weight of the Huber loss
    H->noalias() += w * J.transpose() * J;
    g->noalias() += w * J.transpose() * r;
  }
}

double ReprojectionCost::rms_px(const RigidPose& pose,
                                std::span<const ReprojectionObservation> obs) const {
  if (obs.empty()) return 0.0;
  double s = 0.0;
  for (const auto& o : obs) s += residual(pose, o).squaredNorm();
  return std::sqrt(s / static_cast<double>(obs.size()));
}

SolveReport solve_pose_lm(const ReprojectionCost& cost,
                          std::span<const ReprojectionObservation> obs, RigidPose* pose,
                          const SolverOptions& options) {
  SolveReport rep;
  double lambda = 1e-3;
  double c0 = cost.cost(*pose, obs);
  rep.initial_cost = rep.final_cost = c0;
  if (obs.size() < 3) return rep;
  for (int it = 0; it < options.max_iterations; ++it) {
    ++rep.iterations;
    Eigen::Matrix<double, 6, 6> H;
    Eigen::Matrix<double, 6, 1> g;
    cost.normal_equations(*pose, obs, &H, &g);
    bool improved = false;
    for (int tries = 0; tries < 6 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> A = H;
      A.diagonal() += lambda * H.diagonal() + Eigen::Matrix<double, 6, 1>::Constant(1e-12);
      const Eigen::Matrix<double, 6, 1> step = A.ldlt().solve(-g);
      if (!step.allFinite()) return rep;
      RigidPose next;
      next.R = exp_so3(step.head<3>()) * pose->R;
      next.t = pose->t + step.tail<3>();
      const double c = cost.cost(next, obs);
      if (c < c0) {
        *pose = next;
        improved = true;
        c0 = c;
        lambda = std::max(lambda / 4.0, 1e-9);
        if (step.head<3>().norm() < 1e-9 && step.tail<3>().norm() < 1e-6) {
          rep.final_cost = c0;
          return rep;
        }
      } else {
        lambda *= 8.0;
      }
    }
    if (!improved) break;
  }
  // Re-orthonormalise against drift of the multiplicative updates.
  pose->R = Eigen::Quaterniond(pose->R).normalized().toRotationMatrix();
  rep.final_cost = c0;
  return rep;
}

void append_residuals_px(const ReprojectionCost& cost, const RigidPose& pose,
                         std::span<const ReprojectionObservation> obs,
                         std::vector<std::vector<double>>* per_camera) {
  for (const auto& o : obs) (*per_camera)[o.camera].push_back(cost.residual(pose, o).norm());
}

}  // namespace mimic::marker_pose
