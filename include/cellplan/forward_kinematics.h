// Forward kinematics x = f(q) (the paper's (1.6)) of every link of the tree, and
// the pose and geometric Jacobian of the guided frame.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "cellplan/robot_model.h"

namespace cellplan {

/// Scratch and results of forward kinematics, sized once from a model.
struct KinematicsData {
  explicit KinematicsData(const RobotModel& model) : X_WL(model.links.size(), Pose::Identity()) {}
  std::vector<Pose> X_WL;  ///< pose of every link in the world
};

/// Child pose relative to parent: X_PC(q) = X_PJ * motion(q).
Pose joint_transform(const Joint& joint, double q);

/// X ← X · Rot(axis, angle) for a unit axis through X's origin: a plane rotation of two
/// columns when the axis is a coordinate axis (as URDF joints mostly are), Rodrigues'
/// matrix otherwise.
/// Inline: it runs once per joint in every forward kinematics of ELMO's searches.
inline void post_rotate(Pose& X, const Eigen::Vector3d& axis, double angle) {
  auto R = X.linear();
  // Columns i, j of R turned by angle in their plane (k the axis): R·Rot_k.
  auto plane = [&R](int i, int j, double a) {
    const double c = std::cos(a), s = std::sin(a);
    const Eigen::Vector3d ri = R.col(i), rj = R.col(j);
    R.col(i) = c * ri + s * rj;
    R.col(j) = c * rj - s * ri;
  };
  const double x = axis.x(), y = axis.y(), z = axis.z();
  if (x == 0 && y == 0 && std::abs(z) == 1) {
    plane(0, 1, z * angle);
  } else if (y == 0 && z == 0 && std::abs(x) == 1) {
    plane(1, 2, x * angle);
  } else if (x == 0 && z == 0 && std::abs(y) == 1) {
    plane(2, 0, y * angle);
  } else {
    R = Eigen::Matrix3d(R) * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  }
}

/// X ← X · P. A joint origin without rotation (URDF's rpy="0 0 0", the usual case) only
/// moves the origin: one 3 × 3 by 3 product instead of a full rigid-transform product.
inline void post_multiply(Pose& X, const Pose& P) {
  const auto& R = P.linear();
  if (R(0, 0) == 1 && R(1, 1) == 1 && R(2, 2) == 1 && R(0, 1) == 0 && R(0, 2) == 0 && R(1, 0) == 0 &&
      R(1, 2) == 0 && R(2, 0) == 0 && R(2, 1) == 0) {
    X.translation() += X.linear() * P.translation();
  } else {
    X = X * P;
  }
}

/// Poses of all links for the full model configuration q (size model.dof).
void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data);

/// Pose X_WT of the group's tool link for group coordinates q.
Pose tool_pose(const RobotModel& model, const PlanningGroup& group, const Eigen::VectorXd& q);

/// Pose X_WT and geometric Jacobian of the tool frame: rows 0-2 the velocity of
/// the tool origin, rows 3-5 the angular velocity, both in W, per unit q̇ of the
/// group coordinates. J must have 6 rows and group.dof() columns (not resized,
/// so calls in loops do not allocate).
template <typename JacobianMatrix>
void tool_pose_and_jacobian(const RobotModel& model, const PlanningGroup& group,
                            const Eigen::VectorXd& q, Pose& X_WT, JacobianMatrix& J);

}  // namespace cellplan

#include "cellplan/detail/forward_kinematics_impl.h"
