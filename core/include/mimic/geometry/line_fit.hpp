// Least-squares line fitting in n dimensions and the thesis' recursive segmentation into lines
// with time as a fourth axis (thesis §4.4.2, eq. 4.25-4.35).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace mimic {

using Vector4d = Eigen::Matrix<double, 4, 1>;

struct Line4 {
  Vector4d point = Vector4d::Zero();  // M-bar, the mean of the points (eq. 4.30)
  Vector4d direction =
      Vector4d::Zero();  // d, unit; the principal axis of Q = A^T A (eq. 4.31-4.34)
  // l(t) = point + t direction (eq. 4.25)
  Vector4d at(double t) const { return point + t * direction; }
  double parameter_of(const Vector4d& m) const { return (m - point).dot(direction); }
  // dist_perp(M, l)^2 = |M - M-bar - ((M - M-bar).d) d|^2 (eq. 4.27, 4.29)
  double squared_distance(const Vector4d& m) const;
};

// The least-squares line through the points (eq. 4.28-4.34). One point: direction zero.
Line4 fit_line(std::span<const Vector4d> points);

// Recursive line fitting (§4.4.2): fit all points; if the line's worst orthogonal distance
// exceeds `max_distance` (the thesis' sigma_max, taken per point so that it does not grow with
// the number of points as eq. 4.35's sum does), split at a point M_me and fit both sides again,
// each side sharing M_me. M_me is the point farthest from the chord of the range: the thesis'
// "point of largest error" of the fitted line is often an end of the range, no place to split.
// Returns the indices of the break points, first 0 and last n-1; line k covers [b_k, b_{k+1}].
std::vector<size_t> recursive_line_breaks(std::span<const Vector4d> points, double max_distance);

}  // namespace mimic
