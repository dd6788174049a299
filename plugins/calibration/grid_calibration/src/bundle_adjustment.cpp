// Joint bundle adjustment with Ceres. See bundle_adjustment.hpp.
#include "mimic/grid_calibration/bundle_adjustment.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace mimic::grid_calibration {

namespace {

// Parameter blocks of one camera.
struct CameraBlocks {
  std::array<double, 4> intrinsics{};  // fx fy cx cy
  std::array<double, 5> dist{};        // k1 k2 p1 p2 k3
  std::array<double, 3> rotation{};    // angle-axis, camera_from_world
  std::array<double, 3> translation{};
};

CameraBlocks to_blocks(const CameraModel& c) {
  CameraBlocks b;
  b.intrinsics = {c.K(0, 0), c.K(1, 1), c.K(0, 2), c.K(1, 2)};
  for (int i = 0; i < 5; ++i) b.dist[i] = c.dist(i);
  const Eigen::AngleAxisd aa(c.R);
  const Eigen::Vector3d r = aa.angle() * aa.axis();
  b.rotation = {r(0), r(1), r(2)};
  b.translation = {c.t(0), c.t(1), c.t(2)};
  return b;
}

CameraModel from_blocks(const CameraBlocks& b, const CameraModel& like) {
  CameraModel c = like;
  c.K << b.intrinsics[0], 0.0, b.intrinsics[2], 0.0, b.intrinsics[1], b.intrinsics[3], 0, 0, 1;
  for (int i = 0; i < 5; ++i) c.dist(i) = b.dist[i];
  const Eigen::Vector3d r(b.rotation[0], b.rotation[1], b.rotation[2]);
  const double angle = r.norm();
  c.R = angle > 0 ? Eigen::AngleAxisd(angle, r / angle).toRotationMatrix()
                  : Eigen::Matrix3d::Identity();
  c.t = Eigen::Vector3d(b.translation[0], b.translation[1], b.translation[2]);
  return c;
}

// The camera model of camera.hpp (eq. 3.14-3.16, OpenCV's Brown model), templated for autodiff.
struct ReprojectionCost {
  Eigen::Vector2d observed;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* intr, const T* dist, const T* rot, const T* trans, const T* point,
                  T* residual) const {
    T pc[3];
    ceres::AngleAxisRotatePoint(rot, point, pc);
    pc[0] += trans[0];
    pc[1] += trans[1];
    pc[2] += trans[2];
    const T x = pc[0] / pc[2], y = pc[1] / pc[2];
    const T r2 = x * x + y * y;
    const T radial = 1.0 + r2 * (dist[0] + r2 * (dist[1] + r2 * dist[4]));
    const T xd = x * radial + 2.0 * dist[2] * x * y + dist[3] * (r2 + 2.0 * x * x);
    const T yd = y * radial + dist[2] * (r2 + 2.0 * y * y) + 2.0 * dist[3] * x * y;
    residual[0] = (intr[0] * xd + intr[2] - observed(0)) * inv_sigma;
    residual[1] = (intr[1] * yd + intr[3] - observed(1)) * inv_sigma;
    return true;
  }
};

// (X - X_reported) / sigma: the robot's report as a measurement of the node.
struct NodePriorCost {
  Eigen::Vector3d reported;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* point, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = (point[i] - reported(i)) * inv_sigma;
    return true;
  }
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// One Ceres solve over the inlier observations; updates cams and nodes in place.
ceres::Solver::Summary solve_once(std::vector<CameraBlocks>& cams,
                                  std::vector<std::array<double, 3>>& nodes,
                                  std::span<const Eigen::Vector3d> reported,
                                  std::span<const Observation> obs, const std::vector<bool>& inlier,
                                  const BundleOptions& o) {
  ceres::Problem problem;
  const double inv_px = 1.0 / o.pixel_sigma_px;
  std::vector<bool> node_used(nodes.size(), false);
  for (size_t i = 0; i < obs.size(); ++i) {
    if (!inlier[i]) continue;
    auto& c = cams[obs[i].camera];
    auto* cost = new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 4, 5, 3, 3, 3>(
        new ReprojectionCost{obs[i].pixel, inv_px});
    problem.AddResidualBlock(cost, new ceres::CauchyLoss(o.loss_scale_px * inv_px),
                             c.intrinsics.data(), c.dist.data(), c.rotation.data(),
                             c.translation.data(), nodes[obs[i].node].data());
    node_used[obs[i].node] = true;
  }
  for (size_t k = 0; k < nodes.size(); ++k) {
    if (!node_used[k]) continue;
    if (o.node_sigma_mm > 0.0) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<NodePriorCost, 3, 3>(
                                   new NodePriorCost{reported[k], 1.0 / o.node_sigma_mm}),
                               nullptr, nodes[k].data());
    } else {
      problem.SetParameterBlockConstant(nodes[k].data());
    }
  }
  if (!o.distortion)
    for (auto& c : cams)
      if (problem.HasParameterBlock(c.dist.data()))
        problem.SetParameterBlockConstant(c.dist.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  return summary;
}

}  // namespace

std::vector<double> reprojection_errors_px(std::span<const CameraModel> cameras,
                                           std::span<const Eigen::Vector3d> nodes_mm,
                                           std::span<const Observation> observations) {
  std::vector<double> e;
  e.reserve(observations.size());
  for (const auto& o : observations) {
    const auto p = project(cameras[o.camera], nodes_mm[o.node]);
    e.push_back(p ? (*p - o.pixel).norm() : std::numeric_limits<double>::infinity());
  }
  return e;
}

BundleResult bundle_adjust(std::span<const CameraModel> start,
                           std::span<const Eigen::Vector3d> nodes_mm,
                           std::span<const Observation> observations,
                           const BundleOptions& options) {
  BundleResult r;
  std::vector<CameraBlocks> cams;
  for (const auto& c : start) cams.push_back(to_blocks(c));
  std::vector<std::array<double, 3>> nodes;
  for (const auto& n : nodes_mm) nodes.push_back({n(0), n(1), n(2)});
  for (const auto& o : observations)
    if (o.camera < 0 || o.camera >= static_cast<int>(start.size()) || o.node < 0 ||
        o.node >= static_cast<int>(nodes_mm.size())) {
      r.reason = "an observation names a camera or node that does not exist";
      return r;
    }
  r.inlier.assign(observations.size(), true);
  for (int round = 0;; ++round) {
    const auto summary = solve_once(cams, nodes, nodes_mm, observations, r.inlier, options);
    if (round == 0) r.initial_cost = summary.initial_cost;
    r.final_cost = summary.final_cost;
    r.iterations += static_cast<int>(summary.iterations.size());
    if (!summary.IsSolutionUsable()) {
      r.reason = "the adjustment failed: " + summary.message;
      return r;
    }
    r.cameras.clear();
    for (size_t c = 0; c < cams.size(); ++c) r.cameras.push_back(from_blocks(cams[c], start[c]));
    r.nodes_mm.clear();
    for (const auto& n : nodes) r.nodes_mm.emplace_back(n[0], n[1], n[2]);
    const auto err = reprojection_errors_px(r.cameras, r.nodes_mm, observations);
    // Robust sigma per camera: 1.4826 x median residual norm is about 1.18 sigma for 2D Gaussian
    // residuals; good enough for a rejection threshold.
    std::vector<std::vector<double>> per(cams.size());
    for (size_t i = 0; i < err.size(); ++i)
      if (r.inlier[i]) per[observations[i].camera].push_back(err[i]);
    std::vector<double> limit(cams.size());
    for (size_t c = 0; c < cams.size(); ++c)
      limit[c] = std::max(options.outlier_px, options.outlier_sigmas * 1.4826 * median(per[c]));
    bool rejected = false;
    if (round < options.rejection_rounds)
      for (size_t i = 0; i < err.size(); ++i)
        if (r.inlier[i] && !(err[i] <= limit[observations[i].camera])) {
          r.inlier[i] = false;
          rejected = true;
        }
    if (!rejected) {
      r.residuals.assign(cams.size(), {});
      for (size_t i = 0; i < err.size(); ++i) {
        if (!r.inlier[i]) continue;
        auto& cr = r.residuals[observations[i].camera];
        ++cr.used;
        cr.rms_px += err[i] * err[i];
        cr.max_px = std::max(cr.max_px, err[i]);
      }
      for (auto& cr : r.residuals) cr.rms_px = cr.used ? std::sqrt(cr.rms_px / cr.used) : 0.0;
      r.ok = true;
      return r;
    }
  }
}

}  // namespace mimic::grid_calibration
