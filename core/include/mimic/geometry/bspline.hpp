// Clamped B-spline curves in 3D (thesis §4.4.1.1, eq. 4.12-4.17): basis by the Cox-de Boor
// recursion (eq. 4.13-4.14), chord-length parameters (eq. 4.16), clamped knot vector filled by
// averaging (eq. 4.15, 4.17), evaluation by de Boor's algorithm.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

namespace mimic {

// t_0 = 0, t_i = sum_{j<=i} |P_j - P_{j-1}| / d, t_n = 1 (eq. 4.16). With a total length d of
// zero (all points equal) the parameters are uniform. Needs at least one point.
std::vector<double> chord_length_parameters(std::span<const Eigen::Vector3d> points);

// The clamped knot vector of a degree-p B-spline whose n+1 control points have parameters t
// (eq. 4.15, 4.17): p+1 zeros, u_{j+p} = (1/p) sum_{i=j}^{j+p-1} t_i for j = 1..n-p, p+1 ones;
// m+1 = n+p+2 knots. (The thesis prints the sum's upper bound as h+p+1; the averaging technique it
// cites, Piegl & Tiller eq. 9.8, sums p parameters, which is what "the average of p parameters"
// in the text says.) Needs n >= p, i.e. at least p+1 parameters.
std::vector<double> averaged_clamped_knots(std::span<const double> t, int degree);

class BSplineCurve {
 public:
  BSplineCurve() = default;
  // Throws std::invalid_argument when the sizes do not match (knots = control + degree + 1),
  // the knots decrease, or the degree is below 1.
  BSplineCurve(std::vector<Eigen::Vector3d> control_points, std::vector<double> knots, int degree);

  int degree() const { return degree_; }
  const std::vector<double>& knots() const { return knots_; }
  const std::vector<Eigen::Vector3d>& control_points() const { return control_; }
  double u_min() const { return knots_[degree_]; }
  double u_max() const { return knots_[knots_.size() - 1 - degree_]; }

  // S(u) = sum_i P_i N_{i,p}(u) (eq. 4.12), u clamped to [u_min, u_max].
  Eigen::Vector3d operator()(double u) const;
  // S at every u; faster when u is sorted ascending (the span search then walks forward).
  std::vector<Eigen::Vector3d> evaluate(std::span<const double> u) const;
  // The index k of the knot span with knots[k] <= u < knots[k+1] (the last non-empty span at
  // u_max).
  int find_span(double u) const;
  // The degree+1 non-zero basis values N_{k-p..k,p}(u) on span k (eq. 4.13-4.14).
  void basis(int span, double u, double* n_out) const;

 private:
  Eigen::Vector3d eval_span(int span, double u) const;
  std::vector<Eigen::Vector3d> control_;
  std::vector<double> knots_;
  int degree_ = 3;
};

// The thesis' curve: control points every s-th point of `points` (and the last one), knots
// averaged from the chord-length parameters of those control points (eq. 4.15-4.17). With fewer
// control points than degree+1 the degree is lowered (2 points give a line).
BSplineCurve thesis_bspline(std::span<const Eigen::Vector3d> points, int decimate, int degree = 3);

}  // namespace mimic
