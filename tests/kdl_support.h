// KDL as an independent oracle in the tests: the planning group's chain as a KDL chain.
#pragma once

#include <kdl/chain.hpp>

#include "cellplan/robot_model.h"

namespace cellplan::testing {

/// The group chain as a KDL chain: segment base = parent link frame, joint through
/// the joint origin along the axis in the parent frame, f_tip = X_PJ, inertia of
/// the child link in its own frame (KDL's tip frame).
inline KDL::Chain to_kdl(const RobotModel& m, const PlanningGroup& g) {
  KDL::Chain chain;
  for (int j : g.chain_joints) {
    const Joint& joint = m.joints[static_cast<std::size_t>(j)];
    const Eigen::Vector3d o = joint.X_PJ.translation();
    const Eigen::Vector3d axis = joint.X_PJ.linear() * joint.axis;
    const Eigen::Matrix3d R = joint.X_PJ.linear();
    const KDL::Frame f_tip(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                           KDL::Vector(o.x(), o.y(), o.z()));
    KDL::Joint kj = joint.type == JointType::kFixed
                        ? KDL::Joint(joint.name, KDL::Joint::Fixed)
                        : KDL::Joint(joint.name, KDL::Vector(o.x(), o.y(), o.z()), KDL::Vector(axis.x(), axis.y(), axis.z()),
                                     joint.type == JointType::kPrismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
    const Inertial& in = m.links[static_cast<std::size_t>(joint.child_link)].inertial;
    const Eigen::Matrix3d& I = in.I_Com_L;
    const KDL::RigidBodyInertia inertia(in.mass, KDL::Vector(in.p_LCom.x(), in.p_LCom.y(), in.p_LCom.z()),
                                        KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
    chain.addSegment(KDL::Segment(joint.name, kj, f_tip, inertia));
  }
  return chain;
}


}  // namespace cellplan::testing
