// Frame and naming conventions used throughout cellplan.
//
// Monogram notation (as in Drake and FCL's tests):
//   X_AB     pose (Eigen::Isometry3d) of frame B measured in frame A, so that
//            X_WC = X_WB * X_BC reads right to left without surprises.
//   R_AB     rotation of B in A (Eigen::Matrix3d).
//   p_AB_C   position vector from A's origin to B's origin, expressed in C
//            (p_AB when C == A).
// Frames that recur:
//   W  the world (the paper's inertial frame {0, e_(i)}), z up.
//   L  a link frame as defined by the URDF.
//   J  a joint frame (child link frame at q = 0).
//   T  the guided frame ("tool_link" of the cell): its origin is the guided point
//      (the paper's Q or P), its z axis the hand's approach direction.
// Units: SI throughout (m, rad, s, kg, N, N·m).
#pragma once

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace cellplan {

using Pose = Eigen::Isometry3d;

/// URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) * Ry(pitch) * Rx(roll).
inline Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// The inverse of rotation_from_rpy (pitch in [−π/2, π/2]; at ±π/2 roll absorbs yaw's share).
inline Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
  const double c = std::hypot(R(0, 0), R(1, 0));  // |cos pitch|, exact near the gimbal lock
  const double pitch = std::atan2(-R(2, 0), c);
  if (c < 1e-12) return {std::atan2(-R(1, 2), R(1, 1)), pitch, 0.0};
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

inline Pose pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Pose X = Pose::Identity();
  X.linear() = rotation_from_rpy(rpy.x(), rpy.y(), rpy.z());
  X.translation() = xyz;
  return X;
}

/// The rotation nearest to M (M's polar factor): a rotation read off rounded numbers,
/// orthonormal again.
inline Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

/// Where a closed form's own frames sit on the URDF's chain: its base S in the URDF's
/// base link B (X_BS) and the URDF's flange link F in its end frame E (X_EF). The makers'
/// packages put them elsewhere than the solver's convention (ur_description's base_link
/// is turned by π about axis 1 against the controller's base; a flange frame not at the
/// solver's end frame).
struct SolverFrames {
  Pose X_BS = Pose::Identity();
  Pose X_EF = Pose::Identity();
  bool identity() const { return X_BS.matrix() == Eigen::Matrix4d::Identity() && X_EF.matrix() == Eigen::Matrix4d::Identity(); }
};

}  // namespace cellplan
