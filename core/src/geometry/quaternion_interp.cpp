#include "mimic/geometry/quaternion_interp.hpp"

#include <algorithm>
#include <cmath>

#include "mimic/geometry/rotation.hpp"
#include "mimic/geometry/squad_samples.hpp"

namespace mimic {

size_t make_signs_consistent(std::span<Eigen::Quaterniond> q) {
  size_t flips = 0;
  for (size_t i = 1; i < q.size(); ++i) {
    const Eigen::Quaterniond near = quaternion_near(q[i], q[i - 1]);
    if (near.coeffs() != q[i].coeffs()) ++flips;
    q[i] = near;
  }
  return flips;
}

double rotation_angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // 2 atan2(|v|, |w|) of the relative rotation: unlike 2 acos|a.b| it keeps full precision for
  // small angles (acos loses about 1e-8 rad near 0).
  const Eigen::Quaterniond d = a.conjugate() * b;
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

Eigen::Vector3d quat_log(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return v;  // theta ~ sin theta
  const double theta = std::atan2(s, q.w());
  return v * (theta / s);
}

Eigen::Quaterniond quat_exp(const Eigen::Vector3d& v) {
  const double theta = v.norm();
  if (theta < 1e-12) return Eigen::Quaterniond(1.0, v.x(), v.y(), v.z()).normalized();
  const Eigen::Vector3d axis = v * (std::sin(theta) / theta);
  return Eigen::Quaterniond(std::cos(theta), axis.x(), axis.y(), axis.z());
}

namespace {

// The arc of eq. 4.19 from q0 to q1 along the short way (q1 and -q1 are one orientation, and the
// arc through the nearer is the rotation), with what every parameter t shares.
class SlerpArc {
 public:
  SlerpArc(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1_in) : q0_(q0.coeffs()) {
    const double dot = q0.dot(q1_in);
    q1_ = dot < 0 ? Eigen::Vector4d(-q1_in.coeffs()) : q1_in.coeffs();
    c_ = std::min(std::abs(dot), 1.0);        // cos theta, theta in [0, pi/2]
    s_ = std::sqrt((1.0 - c_) * (1.0 + c_));  // sin theta
    theta_ = s_ < 1e-9 ? 0.0 : std::acos(c_);
  }
  Eigen::Quaterniond at(double t) const {
    Eigen::Quaterniond r;
    if (s_ < 1e-9) {  // lerp and normalise
      r.coeffs() = (1.0 - t) * q0_ + t * q1_;
      return r.normalized();
    }
    // One sine and one cosine: sin((1-t) theta) = sin theta cos(t theta) - cos theta
    // sin(t theta), and the same with the ends swapped past t = 1/2, so that the larger weight is
    // the one computed by difference (no cancellation) and t = 0 and t = 1 give the ends exactly.
    double w0, w1;
    if (t <= 0.5) {
      w1 = std::sin(t * theta_) / s_;
      w0 = std::cos(t * theta_) - c_ * w1;
    } else {
      w0 = std::sin((1.0 - t) * theta_) / s_;
      w1 = std::cos((1.0 - t) * theta_) - c_ * w0;
    }
    r.coeffs() = w0 * q0_ + w1 * q1_;
    // |r|^2 = w0^2 + w1^2 + 2 w0 w1 cos theta = 1 for unit ends (with sin^2 theta = 1 - cos^2
    // theta): one Newton step of 1 / sqrt from 1 then normalises to rounding (error 3/8 e^2 for
    // |r|^2 = 1 + e) without a square root and a division; ends off the unit sphere take the
    // full normalisation.
    const double n2 = r.coeffs().squaredNorm();
    if (std::abs(n2 - 1.0) < 1e-9)
      r.coeffs() *= 1.5 - 0.5 * n2;
    else
      r.normalize();
    return r;
  }

 private:
  Eigen::Vector4d q0_, q1_;
  double c_ = 1, s_ = 0, theta_ = 0;
};

}  // namespace

Eigen::Quaterniond slerp(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1, double t) {
  return SlerpArc(q0, q1).at(t);
}

Eigen::Quaterniond squad_control(const Eigen::Quaterniond& q_prev, const Eigen::Quaterniond& q,
                                 const Eigen::Quaterniond& q_next) {
  const Eigen::Quaterniond qi = q.conjugate();
  // Make both relative rotations take the short way, whatever the caller's signs.
  // (w >= 0: nearest to the identity).
  const Eigen::Quaterniond id = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond a = quaternion_near(qi * q_next, id),
                           b = quaternion_near(qi * q_prev, id);
  const Eigen::Vector3d e = -(quat_log(a) + quat_log(b)) / 4.0;  // eq. 4.21
  return quaternion_near(q * quat_exp(e), q).normalized();
}

Eigen::Quaterniond squad(const Eigen::Quaterniond& q_i, const Eigen::Quaterniond& q_i1,
                         const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t) {
  // The ends: Slerp(q_i, q_i1, t) at t = 0 or 1 is q_i or q_i1 (in q_i's hemisphere), and the
  // outer Slerp's weight 2 t (1 - t) is 0.
  if (t == 0.0) return q_i.normalized();
  if (t == 1.0) return quaternion_near(q_i1, q_i).normalized();
  const Eigen::Quaterniond x = slerp(q_i, q_i1, t), y = slerp(a, b, t);
  return slerp(x, y, 2.0 * t * (1.0 - t));  // eq. 4.20 (slerp takes the short arc)
}

namespace {
// Unit quaternions on one hemisphere after another, as the interpolations need them.
void normalise_with_consistent_signs(std::span<Eigen::Quaterniond> q) {
  for (auto& x : q) x.normalize();
  make_signs_consistent(q);
}

// The nodes normalised with consistent signs, and their control points (eq. 4.21; s_0 = q_0 and
// s_n = q_n).
std::vector<Eigen::Quaterniond> squad_nodes_and_controls(std::vector<Eigen::Quaterniond>& q) {
  normalise_with_consistent_signs(q);
  std::vector<Eigen::Quaterniond> s(q.size());
  for (size_t i = 0; i < q.size(); ++i)
    s[i] = (i == 0 || i + 1 == q.size()) ? q[i] : squad_control(q[i - 1], q[i], q[i + 1]);
  return s;
}
}  // namespace

SquadSpline::SquadSpline(std::vector<Eigen::Quaterniond> q) : q_(std::move(q)) {
  s_ = squad_nodes_and_controls(q_);
}

Eigen::Quaterniond SquadSpline::operator()(size_t i, double t) const {
  if (q_.size() == 1) return q_[0];
  i = std::min(i, q_.size() - 2);
  return squad(q_[i], q_[i + 1], s_[i], s_[i + 1], std::clamp(t, 0.0, 1.0));
}

std::vector<Eigen::Quaterniond> squad_samples(std::vector<Eigen::Quaterniond> q, int k) {
  if (q.size() < 2 || k < 1) {
    normalise_with_consistent_signs(q);
    return q;
  }
  const std::vector<Eigen::Quaterniond> s = squad_nodes_and_controls(q);
  std::vector<Eigen::Quaterniond> out;
  out.reserve((q.size() - 1) * size_t(k) + 1);
  for (size_t i = 0; i + 1 < q.size(); ++i) {
    // squad() at t = j / k with its two inner arcs set up once
    const SlerpArc inner(q[i], q[i + 1]), outer(s[i], s[i + 1]);
    out.push_back(q[i].normalized());
    for (int j = 1; j < k; ++j) {
      const double t = double(j) / k;
      out.push_back(slerp(inner.at(t), outer.at(t), 2.0 * t * (1.0 - t)));
    }
  }
  out.push_back(q.back());
  return out;
}

std::vector<Eigen::Quaterniond> squad_filter(std::span<const Eigen::Quaterniond> in,
                                             double measurement_weight) {
  std::vector<Eigen::Quaterniond> q(in.begin(), in.end());
  normalise_with_consistent_signs(q);
  const size_t n = q.size();
  if (n < 3) return q;
  // q_i^s = f(q_{i-2}, q_{i-1}, q_{i+1}, q_{i+2}): the control points of the neighbours are those
  // of the sequence with q_i left out, so the smooth estimate does not lean on q_i itself.
  std::vector<Eigen::Quaterniond> out(q);
  for (size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Quaterniond s_prev = i == 1 ? q[0] : squad_control(q[i - 2], q[i - 1], q[i + 1]);
    const Eigen::Quaterniond s_next =
        i + 2 == n ? q[n - 1] : squad_control(q[i - 1], q[i + 1], q[i + 2]);
    const double a = rotation_angle_between(q[i - 1], q[i]);
    const double b = rotation_angle_between(q[i], q[i + 1]);
    const double t = (a + b) > 1e-12 ? a / (a + b) : 0.5;
    // qs in q_i's hemisphere first, so that the result keeps q_i's sign.
    const Eigen::Quaterniond qs =
        quaternion_near(squad(q[i - 1], q[i + 1], s_prev, s_next, t), q[i]);
    out[i] = slerp(qs, q[i], measurement_weight);
  }
  return out;
}

}  // namespace mimic
