#include "mimic/geometry/rotation.hpp"

#include <cmath>
#include <numbers>

namespace mimic {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
// cos(ry) below this is gimbal lock: the general formulas would divide ~1e-16 rounding noise by
// cos(ry), so rx and rz would be noise; at the threshold the error of assuming cos(ry) = 0 is
// below 1e-9 rad.
constexpr double kGimbalCos = 1e-9;

// Maps to (-180, 180].
double wrap_deg(double a) {
  if (a > -180.0 && a <= 180.0) return a;  // what fmod and the steps below give: a itself
  a = std::fmod(a, 360.0);
  if (a <= -180.0) a += 360.0;
  if (a > 180.0) a -= 360.0;
  return a;
}

// euler_xyz_deg_from_matrix, given c = hypot(r11, r21) = |cos(ry)| (euler_xyz_deg_near needs c
// too, and hypot is not cheap).
inline Eigen::Vector3d euler_xyz_deg(const Eigen::Matrix3d& R, double c) {
  // With R = Rz Ry Rx: r31 = -sin(ry), r32 = cos(ry) sin(rx), r33 = cos(ry) cos(rx),
  // r21 = sin(rz) cos(ry), r11 = cos(rz) cos(ry). (The printed eq. 3.9 reads r23, r13, r12: that
  // is the inverse order Rx Ry Rz.)
  double rx, ry, rz;
  if (c > kGimbalCos) {
    rx = std::atan2(R(2, 1), R(2, 2));
    ry = std::atan2(-R(2, 0), c);
    rz = std::atan2(R(1, 0), R(0, 0));
  } else {
    // ry = +-90: R = Rz(rz) Ry(+-90) Rx(rx) depends on rz -+ rx only; with rx = 0,
    // r12 = -sin(rz), r22 = cos(rz) for both signs.
    rx = 0.0;
    ry = R(2, 0) < 0 ? std::numbers::pi / 2 : -std::numbers::pi / 2;
    rz = std::atan2(-R(0, 1), R(1, 1));
  }
  return {wrap_deg(rx * kDegPerRad), ry * kDegPerRad, wrap_deg(rz * kDegPerRad)};
}

}  // namespace

Eigen::Matrix3d matrix_from_euler_xyz_deg(const Eigen::Vector3d& rxyz_deg) {
  // eq. 3.5-3.6: R = Rz(phi) Ry(theta) Rx(psi) with psi = rx, theta = ry, phi = rz
  const Eigen::Vector3d r = rxyz_deg * kRadPerDeg;
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Quaterniond quaternion_from_euler_xyz_deg(const Eigen::Vector3d& rxyz_deg) {
  const Eigen::Vector3d r = rxyz_deg * kRadPerDeg;
  return Eigen::Quaterniond(Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d euler_xyz_deg_from_matrix(const Eigen::Matrix3d& R) {
  return euler_xyz_deg(R, std::hypot(R(0, 0), R(1, 0)));
}

Eigen::Vector3d euler_xyz_deg_from_quaternion(const Eigen::Quaterniond& q) {
  return euler_xyz_deg_from_matrix(q.normalized().toRotationMatrix());
}

Eigen::Vector3d euler_xyz_deg_near(const Eigen::Quaterniond& q,
                                   const Eigen::Vector3d& previous_deg) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  const double c = std::hypot(R(0, 0), R(1, 0));
  Eigen::Vector3d e = euler_xyz_deg(R, c);
  if (c <= kGimbalCos) {
    // Keep the previous rx and put the rest into rz: R = Rz(rz) Ry(ry) Rx(rx) is a function of
    // rz - rx (ry = +90) or rz + rx (ry = -90).
    const double rx = wrap_deg(previous_deg.x());
    const double rz0 = e.z();  // the value for rx = 0
    const double rz = e.y() > 0 ? rz0 + rx : rz0 - rx;
    e = {rx, e.y(), wrap_deg(rz)};
  }
  for (int i : {0, 2}) {
    if (std::abs(std::abs(e[i]) - 180.0) < 1e-9 && previous_deg[i] < 0) e[i] = -180.0;
  }
  return e;
}

Eigen::Vector3d kuka_abc_deg(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d e = euler_xyz_deg_from_quaternion(q);
  return {e.z(), e.y(), e.x()};
}

Eigen::Quaterniond quaternion_from_kuka_abc_deg(const Eigen::Vector3d& abc_deg) {
  return quaternion_from_euler_xyz_deg({abc_deg.z(), abc_deg.y(), abc_deg.x()});
}

Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = quaternion_positive_w(q_in.normalized());  // angle in [0, pi]
  const double s = q.vec().norm();
  if (s < 1e-300) return Eigen::Vector3d::Zero();
  // eq. 3.13 inverted: q = [cos(a/2), sin(a/2) k]; atan2 keeps small angles exact, where
  // acos(w) would lose half the digits.
  const double angle = 2.0 * std::atan2(s, q.w());
  return q.vec() * (angle / s);
}

Eigen::Quaterniond quaternion_from_rotation_vector(const Eigen::Vector3d& rotvec_rad) {
  const double angle = rotvec_rad.norm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotvec_rad / angle));
}

Eigen::Vector4d abb_quaternion(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  Eigen::Vector4d v(q.w(), q.x(), q.y(), q.z());
  for (int i = 0; i < 4; ++i) {
    if (v[i] != 0.0) {
      if (v[i] < 0) v = -v;
      break;
    }
  }
  return v;
}

Eigen::Quaterniond quaternion_near(const Eigen::Quaterniond& q,
                                   const Eigen::Quaterniond& previous) {
  if (q.coeffs().dot(previous.coeffs()) < 0) return Eigen::Quaterniond(-q.coeffs());
  return q;
}

Eigen::Quaterniond quaternion_positive_w(const Eigen::Quaterniond& q) {
  return q.w() < 0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

}  // namespace mimic
