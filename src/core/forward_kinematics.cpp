#include "cellplan/forward_kinematics.h"

#include <cassert>
#include <cmath>

namespace cellplan {

Pose joint_transform(const Joint& joint, double q) {
  switch (joint.type) {
    case JointType::kRevolute:
    case JointType::kContinuous: {
      Pose X = joint.X_PJ;
      post_rotate(X, joint.axis, q);
      return X;
    }
    case JointType::kPrismatic: {
      Pose X = joint.X_PJ;
      X.translation() += joint.X_PJ.linear() * (joint.axis * q);
      return X;
    }
    case JointType::kFixed:
      return joint.X_PJ;
  }
  return joint.X_PJ;
}

void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data) {
  assert(q.size() == model.dof);
  assert(data.X_WL.size() == model.links.size());
  data.X_WL[model.root_link] = Pose::Identity();
  for (const Joint& joint : model.joints) {
    const double qj = joint.q_index >= 0 ? q[joint.q_index] : 0.0;
    data.X_WL[joint.child_link] = data.X_WL[joint.parent_link] * joint_transform(joint, qj);
  }
}

Pose tool_pose(const RobotModel& model, const PlanningGroup& group, const Eigen::VectorXd& q) {
  assert(q.size() == group.dof());
  Pose X = Pose::Identity();
  int g = 0;
  for (int j : group.chain_joints) {
    const Joint& joint = model.joints[j];
    X = X * joint_transform(joint, joint.q_index >= 0 ? q[g++] : 0.0);
  }
  return X;
}

}  // namespace cellplan
