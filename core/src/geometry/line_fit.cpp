#include "mimic/geometry/line_fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace mimic {

double Line4::squared_distance(const Vector4d& m) const {
  const Vector4d a = m - point;
  return (a - a.dot(direction) * direction).squaredNorm();
}

Line4 fit_line(std::span<const Vector4d> points) {
  Line4 l;
  if (points.empty()) return l;
  for (const auto& p : points) l.point += p;
  l.point /= double(points.size());  // eq. 4.30
  if (points.size() < 2) return l;
  Eigen::Matrix4d q = Eigen::Matrix4d::Zero();  // Q = A^T A (eq. 4.31-4.32)
  for (const auto& p : points) {
    const Vector4d a = p - l.point;
    q.noalias() += a * a.transpose();
  }
  // Q is symmetric positive semi-definite: its SVD is its eigendecomposition, and the right
  // singular vector of the largest singular value is the eigenvector of the largest eigenvalue
  // (eq. 4.33-4.34).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(q);
  l.direction = es.eigenvectors().col(3);
  // Orient along the points' order so that parameters grow from first to last.
  if ((points.back() - points.front()).dot(l.direction) < 0) l.direction = -l.direction;
  return l;
}

std::vector<size_t> recursive_line_breaks(std::span<const Vector4d> points, double max_distance) {
  std::vector<size_t> breaks;
  if (points.empty()) return breaks;
  breaks.push_back(0);
  if (points.size() == 1) return breaks;
  const double max_d2 = max_distance * max_distance;
  // An explicit stack rather than recursion: a long path must not overflow the call stack. Popping
  // the left part first keeps the breaks in order.
  std::vector<std::pair<size_t, size_t>> todo{{0, points.size() - 1}};  // [b, e] inclusive
  while (!todo.empty()) {
    const auto [b, e] = todo.back();
    todo.pop_back();
    if (e - b < 2) {
      breaks.push_back(e);
      continue;
    }
    const Line4 l = fit_line(points.subspan(b, e - b + 1));
    size_t worst = b;
    double worst_d2 = -1.0;
    for (size_t i = b; i <= e; ++i) {
      const double d2 = l.squared_distance(points[i]);
      if (d2 > worst_d2) {
        worst_d2 = d2;
        worst = i;
      }
    }
    if (worst_d2 <= max_d2) {
      breaks.push_back(e);
      continue;
    }
    // Where to split: the worst point of the least-squares line is often an end of the range (a
    // line fitted through a corner leaves both ends far off), which is no place to split. Split
    // at the point farthest from the chord between the range's ends instead: for a corner or a
    // back-track (in 4D) that is the corner.
    const Vector4d a = points[b], ab = points[e] - points[b];
    const double l2 = ab.squaredNorm();
    double far_d2 = -1.0;
    for (size_t i = b + 1; i < e; ++i) {
      const Vector4d ap = points[i] - a;
      const double k = l2 > 0 ? ap.dot(ab) / l2 : 0.0;
      const double d2 = (ap - k * ab).squaredNorm();
      if (d2 > far_d2) {
        far_d2 = d2;
        worst = i;
      }
    }
    todo.push_back({worst, e});
    todo.push_back({b, worst});
  }
  return breaks;
}

}  // namespace mimic
