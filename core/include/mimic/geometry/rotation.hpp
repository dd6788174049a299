// Orientation representations and the Euler conventions of robot languages (thesis §3.2.2,
// eq. 3.5-3.13).
//
// One convention covers MOTOMAN, KUKA and Fanuc: fixed-axis X-Y-Z rotations, which is the same as
// intrinsic Z-Y'-X'' (eq. 3.5):
//
//   R = Rz(rz) * Ry(ry) * Rx(rx)
//
//   MOTOMAN  C-record  Rx, Ry, Rz              (rx, ry, rz)
//   KUKA     E6POS     A, B, C                 (rz, ry, rx)   A about Z, B about Y, C about X
//   Fanuc    XYZWPR    W, P, R                 (rx, ry, rz)
//
// scipy: Rotation.from_euler("ZYX", [rz, ry, rx]) == Rotation.from_euler("xyz", [rx, ry, rz]).
// The tests check every function here against scipy. Note that the thesis' eq. 3.12 (quaternion
// to Euler) as printed does not invert eq. 3.5 (its psi term reads q_j q_j, its labels phi/psi
// are swapped and the sign inside arcsin belongs to the X-Y-Z intrinsic order); the
// implementation goes through the rotation matrix instead.
//
// UR uses a rotation vector (axis * angle, radians); ABB a unit quaternion written [q1, q2, q3,
// q4] = [w, x, y, z].
//
// Angles in degrees at the edges (robot files), radians inside.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace mimic {

// Fixed-axis X-Y-Z Euler angles in degrees, (rx, ry, rz): R = Rz(rz) Ry(ry) Rx(rx).
Eigen::Matrix3d matrix_from_euler_xyz_deg(const Eigen::Vector3d& rxyz_deg);
Eigen::Quaterniond quaternion_from_euler_xyz_deg(const Eigen::Vector3d& rxyz_deg);

// The inverse: ry in [-90, 90], rx and rz in (-180, 180]. At gimbal lock (|ry| = 90 deg, where
// only rz - rx (ry = +90) or rz + rx (ry = -90) is defined) rx is set to 0. The input matrix must
// be a rotation (orthonormalised by the caller if it comes from measurements).
Eigen::Vector3d euler_xyz_deg_from_matrix(const Eigen::Matrix3d& R);
Eigen::Vector3d euler_xyz_deg_from_quaternion(const Eigen::Quaterniond& q);

// As euler_xyz_deg_from_quaternion, but consecutive points of a path do not jump where the
// representation is ambiguous: at gimbal lock the previous rx is kept (rz takes up the rest), and
// an angle at +-180 takes the sign of the previous one. Controllers interpolate orientations, not
// angles, so this only keeps robot files readable and diff-friendly.
Eigen::Vector3d euler_xyz_deg_near(const Eigen::Quaterniond& q,
                                   const Eigen::Vector3d& previous_deg);

// Robot naming of the same convention.
inline Eigen::Vector3d motoman_rxyz_deg(const Eigen::Quaterniond& q) {
  return euler_xyz_deg_from_quaternion(q);
}
inline Eigen::Vector3d fanuc_wpr_deg(const Eigen::Quaterniond& q) {
  return euler_xyz_deg_from_quaternion(q);
}
// (A, B, C) = (rz, ry, rx)
Eigen::Vector3d kuka_abc_deg(const Eigen::Quaterniond& q);
Eigen::Quaterniond quaternion_from_kuka_abc_deg(const Eigen::Vector3d& abc_deg);

// UR rotation vector: unit axis times angle in radians, angle in [0, pi] (eq. 3.7 / 3.13).
Eigen::Vector3d rotation_vector(const Eigen::Quaterniond& q);
Eigen::Quaterniond quaternion_from_rotation_vector(const Eigen::Vector3d& rotvec_rad);

// ABB: [q1, q2, q3, q4] = [w, x, y, z], normalised, in the hemisphere q1 >= 0 (when q1 == 0, the
// first non-zero component is positive), so that the same orientation always prints the same.
Eigen::Vector4d abb_quaternion(const Eigen::Quaterniond& q);

// q or -q, whichever is closer to `previous` (q and -q are the same orientation, item 7 of
// §3.2.2); interpolation (Slerp, Squad) needs consecutive quaternions in one hemisphere.
Eigen::Quaterniond quaternion_near(const Eigen::Quaterniond& q, const Eigen::Quaterniond& previous);
// q or -q, whichever has w >= 0: one representative per orientation, the rotation angle in
// [0, pi] (eq. 3.13).
Eigen::Quaterniond quaternion_positive_w(const Eigen::Quaterniond& q);
// Sign continuity along a sequence: make_signs_consistent() in quaternion_interp.hpp.

// The cross-product matrix [a]x: skew(a) * b == a.cross(b).
Eigen::Matrix3d skew(const Eigen::Vector3d& a);

// The angle between two orientations is rotation_angle_between() in quaternion_interp.hpp.

}  // namespace mimic
