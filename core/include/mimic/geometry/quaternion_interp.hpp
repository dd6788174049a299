// Quaternion interpolation for orientation smoothing (thesis §4.4.1.2): Slerp (eq. 4.18-4.19),
// Squad (eq. 4.20) with the smoothness control points of eq. 4.21-4.22, and the thesis' Squad
// filter with its weighted Slerp back toward the measurement. Quaternions are unit Eigen
// quaternions; Eigen stores (x, y, z, w) but `w()` is the scalar part.
#pragma once

#include <Eigen/Geometry>
#include <span>
#include <vector>

namespace mimic {

// Flips q_i to -q_i where q_{i-1} . q_i < 0, so that neighbours lie on the same hemisphere
// (q and -q are the same orientation; the interpolations below need the short way). Returns the
// number of flips.
size_t make_signs_consistent(std::span<Eigen::Quaterniond> q);

// Angle in radians between the orientations (0..pi), sign-independent.
double rotation_angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

// ln q of a unit quaternion: the pure quaternion (0, theta * axis) with q = (cos theta, sin theta
// axis); returned as the vector part. exp is its inverse.
Eigen::Vector3d quat_log(const Eigen::Quaterniond& q);
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& v);

// eq. 4.19: sin((1-t) theta)/sin theta q0 + sin(t theta)/sin theta q1, cos theta = q0 . q1, along
// the short arc: q1 is taken in q0's hemisphere (q1 and -q1 are one orientation), so the result
// is in q0's. Lerp + normalise when theta is tiny.
Eigen::Quaterniond slerp(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1, double t);

// eq. 4.21: s_i = q_i exp(-(ln(q_i^-1 q_{i+1}) + ln(q_i^-1 q_{i-1})) / 4)
Eigen::Quaterniond squad_control(const Eigen::Quaterniond& q_prev, const Eigen::Quaterniond& q,
                                 const Eigen::Quaterniond& q_next);

// eq. 4.20: Slerp(Slerp(q_i, q_i1, t), Slerp(a, b, t), 2 t (1 - t))
Eigen::Quaterniond squad(const Eigen::Quaterniond& q_i, const Eigen::Quaterniond& q_i1,
                         const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t);

// A C1 spherical spline through q_0..q_n (eq. 4.22), s_0 = q_0 and s_n = q_n at the ends.
// Signs are made consistent on construction.
class SquadSpline {
 public:
  explicit SquadSpline(std::vector<Eigen::Quaterniond> q);
  size_t size() const { return q_.size(); }
  // Segment i (0 <= i < n), t in [0, 1].
  Eigen::Quaterniond operator()(size_t i, double t) const;
  const std::vector<Eigen::Quaterniond>& nodes() const { return q_; }

 private:
  std::vector<Eigen::Quaterniond> q_, s_;
};

// The thesis' orientation filter (§4.4.1.2): for 0 < i < n, q_i^s = Squad(q_{i-1}, q_{i+1},
// s_{i-1}, s_{i+1}, t) with the control points of the sequence without q_i (the thesis: q_i^s =
// f(q_{i-2}, q_{i-1}, q_{i+1}, q_{i+2})), t the angular chord-length position of q_i between its
// neighbours, then q_i^filt = Slerp(q_i^s, q_i, weight): weight 0 keeps the Squad value, 1 the
// measurement. The end points stay as measured. Returns quaternions with consistent signs.
std::vector<Eigen::Quaterniond> squad_filter(std::span<const Eigen::Quaterniond> q,
                                             double measurement_weight);

}  // namespace mimic
