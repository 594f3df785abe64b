// Forward kinematics x = f(q) (the paper's (1.6)) of every link of the tree, and
// the pose and geometric Jacobian of the guided frame.
#pragma once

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
void post_rotate(Pose& X, const Eigen::Vector3d& axis, double angle);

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
