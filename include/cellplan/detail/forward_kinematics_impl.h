#pragma once
// Template body of tool_pose_and_jacobian; included by forward_kinematics.h.

#include "cellplan/generated_kinematics.h"

namespace cellplan {

template <typename JacobianMatrix>
void tool_pose_and_jacobian(const RobotModel& model, const PlanningGroup& group,
                            const Eigen::VectorXd& q, Pose& X_WT, JacobianMatrix& J) {
  if (group.generated) {
    double p[3], R[9], Jc[6 * kMaxGroupDof];
    group.generated->tool_pose_jacobian(q.data(), p, R, Jc);
    X_WT.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    X_WT.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R);
    for (int a = 0; a < group.dof(); ++a) {
      for (int i = 0; i < 6; ++i) J(i, a) = Jc[6 * a + i];
    }
    if (group.mounted) {
      // The compiled code knows base to flange: rotate into W, move the reference
      // point from the flange to the TCP (v_T = v_F + ω × r_FT).
      const Eigen::Matrix3d R_WB = group.X_WB.linear();
      const Pose X_WF = group.X_WB * X_WT;
      X_WT = X_WF * group.X_FT;
      const Eigen::Vector3d r = X_WT.translation() - X_WF.translation();
      for (int a = 0; a < group.dof(); ++a) {
        const Eigen::Vector3d w = R_WB * Eigen::Vector3d(J(3, a), J(4, a), J(5, a));
        const Eigen::Vector3d v = R_WB * Eigen::Vector3d(J(0, a), J(1, a), J(2, a)) + w.cross(r);
        for (int i = 0; i < 3; ++i) {
          J(i, a) = v[i];
          J(3 + i, a) = w[i];
        }
      }
    }
    return;
  }
  // Pass 1: pose of each chain joint frame; remember axis and origin in W.
  constexpr int kMax = kMaxGroupDof;
  Eigen::Vector3d axis_W[kMax];
  Eigen::Vector3d origin_W[kMax];
  bool prismatic[kMax];
  Pose X = Pose::Identity();
  int g = 0;
  for (int j : group.chain_joints) {
    const Joint& joint = model.joints[j];
    if (joint.q_index < 0) {
      post_multiply(X, joint.X_PJ);
      continue;
    }
    post_multiply(X, joint.X_PJ);  // the joint frame in W
    axis_W[g] = X.linear() * joint.axis;
    origin_W[g] = X.translation();
    prismatic[g] = joint.type == JointType::kPrismatic;
    // The joint's motion applied in place (X · motion(q)), not as a second product.
    if (prismatic[g]) {
      X.translation() += axis_W[g] * q[g];
    } else {
      post_rotate(X, joint.axis, q[g]);
    }
    ++g;
  }
  X_WT = X;
  const Eigen::Vector3d p_WT = X_WT.translation();
  for (int a = 0; a < g; ++a) {
    if (prismatic[a]) {
      J.template block<3, 1>(0, a) = axis_W[a];
      J.template block<3, 1>(3, a).setZero();
    } else {
      J.template block<3, 1>(0, a) = axis_W[a].cross(p_WT - origin_W[a]);
      J.template block<3, 1>(3, a) = axis_W[a];
    }
  }
}

}  // namespace cellplan
