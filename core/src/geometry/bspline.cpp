#include "mimic/geometry/bspline.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mimic {

std::vector<double> chord_length_parameters(std::span<const Eigen::Vector3d> points) {
  const size_t n = points.size();
  std::vector<double> t(n, 0.0);
  if (n < 2) return t;
  double d = 0.0;  // eq. 4.16
  for (size_t i = 1; i < n; ++i) {
    d += (points[i] - points[i - 1]).norm();
    t[i] = d;
  }
  if (!(d > 0.0)) {
    for (size_t i = 0; i < n; ++i) t[i] = double(i) / double(n - 1);
    return t;
  }
  for (size_t i = 1; i < n; ++i) t[i] /= d;
  t[n - 1] = 1.0;
  return t;
}

std::vector<double> averaged_clamped_knots(std::span<const double> t, int degree) {
  const int p = degree;
  const int n = int(t.size()) - 1;  // n+1 control points
  if (p < 1 || n < p)
    throw std::invalid_argument("averaged_clamped_knots: " + std::to_string(t.size()) +
                                " parameters are too few for degree " + std::to_string(p));
  std::vector<double> u(size_t(n + p + 2), 0.0);
  for (int j = 1; j <= n - p; ++j) {  // eq. 4.17
    double s = 0.0;
    for (int i = j; i <= j + p - 1; ++i) s += t[size_t(i)];
    u[size_t(j + p)] = s / p;
  }
  for (int k = n + 1; k <= n + p + 1; ++k) u[size_t(k)] = 1.0;  // eq. 4.15
  return u;
}

BSplineCurve::BSplineCurve(std::vector<Eigen::Vector3d> control_points, std::vector<double> knots,
                           int degree)
    : control_(std::move(control_points)), knots_(std::move(knots)), degree_(degree) {
  if (degree_ < 1) throw std::invalid_argument("BSplineCurve: degree must be at least 1");
  if (control_.size() < size_t(degree_ + 1) || knots_.size() != control_.size() + degree_ + 1)
    throw std::invalid_argument("BSplineCurve: " + std::to_string(control_.size()) +
                                " control points and " + std::to_string(knots_.size()) +
                                " knots do not make a degree-" + std::to_string(degree_) +
                                " curve (knots must be control points + degree + 1)");
  for (size_t i = 1; i < knots_.size(); ++i)
    if (!(knots_[i] >= knots_[i - 1]))
      throw std::invalid_argument("BSplineCurve: knot " + std::to_string(i) + " decreases");
  if (!(u_max() > u_min())) throw std::invalid_argument("BSplineCurve: empty parameter range");
}

int BSplineCurve::find_span(double u) const {
  const int n = int(control_.size()) - 1;
  if (u >= knots_[size_t(n + 1)]) {
    int k = n;
    while (k > degree_ && knots_[size_t(k)] >= knots_[size_t(k + 1)]) --k;
    return k;
  }
  if (u <= knots_[size_t(degree_)]) return degree_;
  auto it = std::upper_bound(knots_.begin() + degree_, knots_.begin() + n + 1, u);
  return int(it - knots_.begin()) - 1;
}

void BSplineCurve::basis(int span, double u, double* n_out) const {
  // The triangular scheme of eq. 4.14 restricted to the p+1 functions non-zero on this span
  // (Piegl & Tiller, A2.2), which avoids the 0/0 terms of repeated knots.
  const int p = degree_;
  double left[16], right[16];
  n_out[0] = 1.0;
  for (int j = 1; j <= p; ++j) {
    left[j] = u - knots_[size_t(span + 1 - j)];
    right[j] = knots_[size_t(span + j)] - u;
    double saved = 0.0;
    for (int r = 0; r < j; ++r) {
      const double denom = right[r + 1] + left[j - r];
      const double temp = denom != 0.0 ? n_out[r] / denom : 0.0;
      n_out[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    n_out[j] = saved;
  }
}

Eigen::Vector3d BSplineCurve::eval_span(int span, double u) const {
  double n[16];
  basis(span, u, n);
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  for (int r = 0; r <= degree_; ++r) s += n[r] * control_[size_t(span - degree_ + r)];
  return s;
}

Eigen::Vector3d BSplineCurve::operator()(double u) const {
  u = std::clamp(u, u_min(), u_max());
  return eval_span(find_span(u), u);
}

std::vector<Eigen::Vector3d> BSplineCurve::evaluate(std::span<const double> us) const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(us.size());
  const int n = int(control_.size()) - 1;
  int span = degree_;
  double prev = -1e300;
  for (double u : us) {
    u = std::clamp(u, u_min(), u_max());
    if (u < prev || u >= u_max()) {
      span = find_span(u);
    } else {
      while (span < n && u >= knots_[size_t(span + 1)]) ++span;  // sorted input: walk forward
    }
    prev = u;
    out.push_back(eval_span(span, u));
  }
  return out;
}

BSplineCurve thesis_bspline(std::span<const Eigen::Vector3d> points, int decimate, int degree) {
  if (points.size() < 2)
    throw std::invalid_argument("thesis_bspline: needs at least 2 points, got " +
                                std::to_string(points.size()));
  if (decimate < 1) throw std::invalid_argument("thesis_bspline: decimate must be at least 1");
  std::vector<Eigen::Vector3d> control;  // D = {P_0, P_s, P_2s, ...} and the last point
  for (size_t i = 0; i < points.size(); i += size_t(decimate)) control.push_back(points[i]);
  if ((points.size() - 1) % size_t(decimate) != 0) control.push_back(points.back());
  const int p = std::min(degree, int(control.size()) - 1);
  const auto t = chord_length_parameters(control);
  auto knots = averaged_clamped_knots(t, p);
  return BSplineCurve(std::move(control), std::move(knots), p);
}

}  // namespace mimic
