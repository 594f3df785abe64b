// Forward kinematics of the paper's arm against (1.7a-d) and the tip formulas, and
// the tool Jacobian against central finite differences on two robots.
#include "cellplan/forward_kinematics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cellplan/random.h"
#include "cellplan/support_points.h"
#include "cellplan/urdf_loader.h"
#include "test_support.h"

namespace cellplan {
namespace {

using testing::kL1;
using testing::kL2;
using testing::kL3;
using testing::kL4;

Eigen::VectorXd random_q(const JointLimits& limits, Rng& rng) {
  Eigen::VectorXd q(limits.size());
  for (int i = 0; i < limits.size(); ++i) {
    const double lo = std::isfinite(limits.lower()[i]) ? limits.lower()[i] : -M_PI;
    const double hi = std::isfinite(limits.upper()[i]) ? limits.upper()[i] : M_PI;
    q[i] = rng.uniform(lo, hi);
  }
  return q;
}

TEST(ForwardKinematics, PaperArmReproducesEquations1_7) {
  const Cell& cell = testing::paper_cell();
  const int hand = cell.robot.link_index("hand");
  ASSERT_GE(hand, 0);
  KinematicsData data(cell.robot);
  Rng rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::VectorXd q = random_q(cell.group.limits, rng);
    const double q1 = q[0], q2 = q[1], q3 = q[2], q4 = q[3];
    // (1.7a-c) for the wrist P, the origin of the hand link.
    forward_kinematics(cell.robot, cell.group.to_full(q), data);
    const Eigen::Vector3d P = data.X_WL[static_cast<std::size_t>(hand)].translation();
    const double r = kL2 * std::cos(q2) - kL3 * std::cos(q2 + q3);
    const double zeta = kL1 + kL2 * std::sin(q2) - kL3 * std::sin(q2 + q3);
    EXPECT_NEAR(P.x(), r * std::cos(q1), 1e-14);
    EXPECT_NEAR(P.y(), r * std::sin(q1), 1e-14);
    EXPECT_NEAR(P.z(), zeta, 1e-14);
    // The tip Q and the hand orientation (1.7d): R_WT = Rz(q1) Ry(pi - chi).
    const Pose X_WT = tool_pose(cell.robot, cell.group, q);
    const double phi = q2 + q3 + q4;
    const double rq = r + kL4 * std::cos(phi), zq = zeta + kL4 * std::sin(phi);
    EXPECT_NEAR(X_WT.translation().x(), rq * std::cos(q1), 1e-14);
    EXPECT_NEAR(X_WT.translation().y(), rq * std::sin(q1), 1e-14);
    EXPECT_NEAR(X_WT.translation().z(), zq, 1e-14);
    const double chi = phi - 1.5 * M_PI;
    EXPECT_LT((X_WT.linear() - hand_angle_rotation(q1, chi)).cwiseAbs().maxCoeff(), 1e-14);
    // The same pose from forward_kinematics of the whole tree.
    const Pose& X_tip = data.X_WL[static_cast<std::size_t>(cell.group.tool_link)];
    EXPECT_LT((X_tip.matrix() - X_WT.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(ForwardKinematics, PaperArmJacobianDeterminant) {
  // |∂f/∂q| = -L2 L3 sin q3 (the paper, after (1.7)): with x = (theta, r, zeta, chi)
  // the Jacobian is block triangular, and its (r, zeta) x (q2, q3) block carries it.
  const Cell& cell = testing::paper_cell();
  Rng rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = random_q(cell.group.limits, rng);
    const double q2 = q[1], q3 = q[2];
    Eigen::Matrix2d Jp;
    Jp << -kL2 * std::sin(q2) + kL3 * std::sin(q2 + q3), kL3 * std::sin(q2 + q3),
        kL2 * std::cos(q2) - kL3 * std::cos(q2 + q3), -kL3 * std::cos(q2 + q3);
    EXPECT_NEAR(Jp.determinant(), -kL2 * kL3 * std::sin(q3), 1e-14);
  }
}

/// A 6-joint test robot with every joint type, tilted axes and offsets.
const char* kTestRobot = R"(<?xml version="1.0"?>
<robot name="test6">
  <link name="base"/>
  <joint name="slide" type="prismatic">
    <parent link="base"/><child link="carriage"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0.1 0.2 0.3"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" velocity="0.5" effort="200"/>
  </joint>
  <link name="carriage"/>
  <joint name="a" type="continuous">
    <parent link="carriage"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="2" effort="50"/>
  </joint>
  <link name="l1"/>
  <joint name="b" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.1" rpy="0 0.3 0"/>
    <axis xyz="0 1 1"/>
    <limit lower="-2" upper="2" velocity="2" effort="50"/>
  </joint>
  <link name="l2"/>
  <joint name="fixed_offset" type="fixed">
    <parent link="l2"/><child link="l2b"/>
    <origin xyz="0.2 0.01 0" rpy="0.5 0 -0.4"/>
  </joint>
  <link name="l2b"/>
  <joint name="c" type="revolute">
    <parent link="l2b"/><child link="l3"/>
    <origin xyz="0.25 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" velocity="2" effort="30"/>
  </joint>
  <link name="l3"/>
  <joint name="d" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.1 0 0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" velocity="3" effort="10"/>
  </joint>
  <link name="l4"/>
  <joint name="e" type="revolute">
    <parent link="l4"/><child link="flange"/>
    <origin xyz="0.08 0 0" rpy="0 0 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-3" upper="3" velocity="3" effort="10"/>
  </joint>
  <link name="flange"/>
  <joint name="tcp" type="fixed">
    <parent link="flange"/><child link="tool"/>
    <origin xyz="0.03 0.02 0.1" rpy="0.2 -0.1 0.3"/>
  </joint>
  <link name="tool"/>
  <joint name="side" type="revolute">
    <parent link="l1"/><child link="side_arm"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="1"/>
  </joint>
  <link name="side_arm"/>
</robot>)";

Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

void check_jacobian(const RobotModel& model, const PlanningGroup& group, int seed) {
  Rng rng(static_cast<std::uint64_t>(seed));
  const int n = group.dof();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  const double h = 1e-6;  // central differences: error O(h²) ≈ 1e-12 here
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_q(group.limits, rng);
    Pose X;
    tool_pose_and_jacobian(model, group, q, X, J);
    EXPECT_LT((X.matrix() - tool_pose(model, group, q).matrix()).cwiseAbs().maxCoeff(), 1e-14);
    for (int a = 0; a < n; ++a) {
      Eigen::VectorXd qp = q, qm = q;
      qp[a] += h;
      qm[a] -= h;
      const Pose Xp = tool_pose(model, group, qp), Xm = tool_pose(model, group, qm);
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::Vector3d w = rotation_log(Xp.linear() * Xm.linear().transpose()) / (2 * h);
      EXPECT_LT((J.block<3, 1>(0, a) - v).norm(), 1e-8) << "column " << a;
      EXPECT_LT((J.block<3, 1>(3, a) - w).norm(), 1e-8) << "column " << a;
    }
  }
}

TEST(ToolJacobian, MatchesCentralDifferencesOnPaperArm) {
  const Cell& cell = testing::paper_cell();
  check_jacobian(cell.robot, cell.group, 11);
}

TEST(ToolJacobian, MatchesCentralDifferencesOnSixJointTree) {
  const RobotModel model = parse_urdf(kTestRobot, "/tmp/test6.urdf");
  const auto group = make_planning_group(model, "tool");
  ASSERT_TRUE(group);
  EXPECT_EQ(group->dof(), 6);  // "side" is off the path to the tool
  EXPECT_EQ(model.dof, 7);
  check_jacobian(model, *group, 12);
}

TEST(ForwardKinematics, TreeBranchMovesOnlyItsLink) {
  const RobotModel model = parse_urdf(kTestRobot, "/tmp/test6.urdf");
  KinematicsData a(model), b(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dof);
  forward_kinematics(model, q, a);
  const int side_q = model.joints[static_cast<std::size_t>(model.links[static_cast<std::size_t>(model.link_index("side_arm"))].parent_joint)].q_index;
  q[side_q] = 0.7;
  forward_kinematics(model, q, b);
  for (std::size_t l = 0; l < model.links.size(); ++l) {
    const bool moved = (a.X_WL[l].matrix() - b.X_WL[l].matrix()).cwiseAbs().maxCoeff() > 1e-12;
    EXPECT_EQ(moved, model.links[l].name == "side_arm") << model.links[l].name;
  }
}

TEST(ForwardKinematics, PostRotateIsTheAxisAngleRotationForEveryAxis) {
  // The plane-rotation shortcut for ±x, ±y, ±z and Rodrigues for any other axis, against
  // Eigen's angle-axis matrix, on a random pose.
  Rng rng(7);
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                  -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                  Eigen::Vector3d(1, 2, -2) / 3.0};
  for (int t = 0; t < 50; ++t) {
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(rng.uniform(-M_PI, M_PI), Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), 1).normalized())
                     .toRotationMatrix();
    X.translation() = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    for (const Eigen::Vector3d& axis : axes) {
      const double angle = rng.uniform(-7, 7);
      Pose Y = X;
      post_rotate(Y, axis, angle);
      const Eigen::Matrix3d expected = X.linear() * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      EXPECT_LT((Y.linear() - expected).cwiseAbs().maxCoeff(), 1e-14) << axis.transpose() << " by " << angle;
      EXPECT_EQ(Y.translation(), X.translation());
    }
  }
}

}  // namespace
}  // namespace cellplan
