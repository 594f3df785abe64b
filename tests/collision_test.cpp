// Collision checking: hand-built scenes with exact answers, tunnelling, clearance,
// containment, invariance under a rigid motion of the whole cell, lazy = eager, and
// the paper's cell.
#include "cellplan/collision_scene.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "cellplan/forward_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/urdf_loader.h"
#include "test_support.h"

namespace cellplan {
namespace {

/// A slider along x carrying a 0.04 m cube (its centre at the joint value), or a
/// revolute arm about z carrying a 0.5 x 0.02 x 0.02 bar from 0.05 to 0.55 along x.
const char* kSlider = R"(<?xml version="1.0"?>
<robot name="slider"><link name="base"/>
  <joint name="x" type="prismatic"><parent link="base"/><child link="cart"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <link name="cart"><collision><geometry><box size="0.04 0.04 0.04"/></geometry></collision></link>
</robot>)";
const char* kArm = R"(<?xml version="1.0"?>
<robot name="arm"><link name="base"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="bar"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <link name="bar"><collision><origin xyz="0.3 0 0"/><geometry><box size="0.5 0.02 0.02"/></geometry></collision></link>
</robot>)";

struct Robot {
  RobotModel model;
  PlanningGroup group;
};
Robot robot(const char* urdf, const std::string& tool) {
  Robot r{parse_urdf(urdf, "/tmp/test.urdf"), {}};
  r.group = *make_planning_group(r.model, tool);
  return r;
}

WorldObject box(const std::string& name, const Eigen::Vector3d& size, const Eigen::Vector3d& at) {
  WorldObject o;
  o.name = name;
  o.geometry.shape = Geometry::Shape::kBox;
  o.geometry.box_size = size;
  o.X_WO.translation() = at;
  return o;
}

Eigen::VectorXd q1(double x) { return Eigen::VectorXd::Constant(1, x); }

TEST(CollisionScene, SliderDistancesAreExact) {
  const Robot r = robot(kSlider, "cart");
  // Obstacle face at x = 0.9; the cube's face at q + 0.02: distance 0.88 − q.
  const CollisionScene scene(r.model, r.group, {box("wall", {0.2, 1, 1}, {1.0, 0, 0})}, CollisionOptions{});
  CollisionChecker checker(scene);
  for (double q : {-1.0, 0.0, 0.3, 0.7, 0.87}) {
    const ContactReport c = checker.proximity(q1(q));
    EXPECT_NEAR(c.distance, 0.88 - q, 1e-9) << q;
    EXPECT_EQ(c.body_a, "cart");
    EXPECT_EQ(c.body_b, "wall");
    EXPECT_FALSE(checker.check_configuration(q1(q)).collision);
  }
  EXPECT_TRUE(checker.check_configuration(q1(0.89)).collision);   // overlapping
  EXPECT_TRUE(checker.check_configuration(q1(0.88)).collision);   // touching
  EXPECT_TRUE(checker.check_motion(q1(0.0), q1(0.8)).feasible);
  const MotionReport m = checker.check_motion(q1(0.0), q1(1.5));
  EXPECT_FALSE(m.feasible);
  EXPECT_NEAR(m.s_blocked * 1.5, 0.88, 1e-4);  // first contact at q = 0.88
}

TEST(CollisionScene, ThinWallThatACoarseDiscreteCheckWouldMiss) {
  const Robot r = robot(kSlider, "cart");
  // A 1 mm wall at x = 0.33: samples every 0.1 see the cube at [s ± 0.02] and miss it.
  const CollisionScene scene(r.model, r.group, {box("foil", {0.001, 1, 1}, {0.33, 0, 0})}, CollisionOptions{});
  CollisionChecker checker(scene);
  for (int i = 0; i <= 10; ++i) EXPECT_FALSE(checker.check_configuration(q1(0.1 * i)).collision) << i;
  const MotionReport m = checker.check_motion(q1(0.0), q1(1.0));
  EXPECT_FALSE(m.feasible);
  EXPECT_NEAR(m.s_blocked, 0.33 - 0.0005 - 0.02, 1e-4);
  EXPECT_EQ(m.contact.body_b, "foil");
  EXPECT_TRUE(checker.check_motion(q1(0.0), q1(0.2)).feasible);
}

TEST(CollisionScene, RevoluteSweepThroughAThinPost) {
  const Robot r = robot(kArm, "bar");
  // A 2 mm post at radius 0.4 on the x axis: the bar sweeps through it from −0.5 to 0.5 rad.
  const CollisionScene scene(r.model, r.group, {box("post", {0.002, 0.002, 1}, {0.4, 0, 0})}, CollisionOptions{});
  CollisionChecker checker(scene);
  EXPECT_FALSE(checker.check_configuration(q1(-0.5)).collision);
  EXPECT_FALSE(checker.check_configuration(q1(0.5)).collision);
  const MotionReport m = checker.check_motion(q1(-0.5), q1(0.5));
  EXPECT_FALSE(m.feasible);
  // First contact where the bar's side (half width 0.01) reaches the post's corner.
  const double angle = -0.5 + m.s_blocked;
  EXPECT_LT(angle, 0.0);
  EXPECT_GT(angle, -0.06);
  // Passing above the post (it is lowered below the bar): feasible, and dense sampling agrees.
  const CollisionScene low(r.model, r.group, {box("post", {0.002, 0.002, 0.1}, {0.4, 0, -0.07})}, CollisionOptions{});
  CollisionChecker c2(low);
  EXPECT_TRUE(c2.check_motion(q1(-0.5), q1(0.5)).feasible);
  for (int i = 0; i <= 1000; ++i) EXPECT_GT(c2.proximity(q1(-0.5 + i / 1000.0)).distance, 0.0);
}

TEST(CollisionScene, ClearanceMargin) {
  const Robot r = robot(kSlider, "cart");
  const std::vector<WorldObject> wall{box("wall", {0.2, 1, 1}, {1.0, 0, 0})};
  const Eigen::VectorXd q = q1(0.876);  // 4 mm from the wall
  CollisionOptions tight;
  tight.clearance = 0.005;
  CollisionOptions loose;
  loose.clearance = 0.003;
  const CollisionScene st(r.model, r.group, wall, tight), sl(r.model, r.group, wall, loose);
  CollisionChecker ct(st), cl(sl);
  const ContactReport c = ct.check_configuration(q);
  EXPECT_TRUE(c.collision);
  EXPECT_NEAR(c.distance, 0.004, 1e-9);
  EXPECT_FALSE(cl.check_configuration(q).collision);
  // A motion that ends 4 mm from the wall: blocked by the 5 mm margin where it is 5 mm away.
  const MotionReport m = ct.check_motion(q1(0.0), q);
  EXPECT_FALSE(m.feasible);
  EXPECT_NEAR(m.s_blocked * 0.876, 0.875, 1e-4);
  EXPECT_TRUE(cl.check_motion(q1(0.0), q).feasible);
}

TEST(CollisionScene, ContainmentCounts) {
  const Robot r = robot(kSlider, "cart");
  const CollisionScene scene(r.model, r.group, {box("crate", {1, 1, 1}, {0, 0, 0})}, CollisionOptions{});
  CollisionChecker checker(scene);
  const ContactReport c = checker.check_configuration(q1(0.1));  // the cube wholly inside the crate
  EXPECT_TRUE(c.collision);
  EXPECT_EQ(c.distance, 0.0);
  EXPECT_FALSE(checker.check_configuration(q1(1.5)).collision);
}

/// The paper cell with a rigid transform X applied to everything: the robot's base
/// (a fixed root joint) and every object.
Cell moved_paper_cell(const Pose& X) {
  Cell cell = testing::paper_cell();
  RobotModel& m = cell.robot;
  Link world;
  world.name = "world";
  Joint fix;
  fix.name = "world_fixed";
  fix.type = JointType::kFixed;
  fix.parent_link = static_cast<int>(m.links.size());
  fix.child_link = m.root_link;
  fix.X_PJ = X;
  m.links[static_cast<std::size_t>(m.root_link)].parent_joint = static_cast<int>(m.joints.size());
  m.links.push_back(world);
  m.root_link = fix.parent_link;
  m.joints.insert(m.joints.begin(), fix);  // parents before children
  for (Link& l : m.links) {
    if (l.parent_joint >= 0 && l.name != m.links[static_cast<std::size_t>(fix.child_link)].name) ++l.parent_joint;
  }
  m.links[static_cast<std::size_t>(fix.child_link)].parent_joint = 0;
  cell.group = *make_planning_group(m, "tip");
  for (WorldObject& o : cell.objects) o.X_WO = X * o.X_WO;
  return cell;
}

TEST(CollisionScene, SameAnswersWhenTheWholeCellMoves) {
  const Cell& cell = testing::paper_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  Rng rng(21);
  for (int t = 0; t < 3; ++t) {
    Pose X = Pose::Identity();
    X.linear() = Eigen::AngleAxisd(rng.uniform(-3, 3), Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized())
                     .toRotationMatrix();
    X.translation() = Eigen::Vector3d(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    const Cell moved = moved_paper_cell(X);
    // The guided frame moves with the cell.
    const Eigen::Vector4d q0(1.0, -0.5, 4.0, 1.0);
    EXPECT_LT((tool_pose(moved.robot, moved.group, q0).matrix() - (X * tool_pose(cell.robot, cell.group, q0)).matrix()).cwiseAbs().maxCoeff(), 1e-12);
    const CollisionScene ms(moved);
    CollisionChecker mc(ms);
    int collisions = 0;
    for (int i = 0; i < 200; ++i) {
      Eigen::VectorXd q(4);
      for (int a = 0; a < 4; ++a) q[a] = rng.uniform(cell.group.limits.lower()[a], cell.group.limits.upper()[a]);
      const ContactReport a = checker.check_configuration(q), b = mc.check_configuration(q);
      EXPECT_EQ(a.collision, b.collision) << q.transpose();
      collisions += a.collision ? 1 : 0;
      const ContactReport pa = checker.proximity(q), pb = mc.proximity(q);
      EXPECT_NEAR(pa.distance, pb.distance, 1e-7);
    }
    EXPECT_GT(collisions, 5);   // the samples include collisions ...
    EXPECT_LT(collisions, 195);  // ... and free configurations
  }
}

TEST(CollisionScene, AdjacentLinksAreAllowedAndOthersChecked) {
  const Cell& cell = testing::paper_cell();
  const CollisionScene scene(cell);
  bool column_upper = false, column_forearm = false;
  for (const AllowedPair& p : scene.allowed_pairs()) {
    column_upper |= (p.a == "column" && p.b == "upper_arm") && p.reason == "adjacent";
    column_forearm |= (p.a == "column" && p.b == "forearm");
  }
  EXPECT_TRUE(column_upper);
  EXPECT_FALSE(column_forearm);
  // 4 links × 2 objects, plus column–forearm, column–hand, upper_arm–hand.
  EXPECT_EQ(scene.num_checked_pairs(), 8 + 3);
  // Optionally, self pairs never in contact in the samples are skipped too.
  CollisionOptions skip = cell.planner.collision;
  skip.skip_never_touching = true;
  skip.sampling = 2000;
  const CollisionScene fewer(cell, skip);
  int never = 0;
  for (const AllowedPair& p : fewer.allowed_pairs()) never += p.reason == "never in contact (sampled)" ? 1 : 0;
  EXPECT_EQ(fewer.num_checked_pairs(), 8 + 3 - never);
  // The folded arm brings the hand to the column: that pair is seen in contact.
  bool hand_column_checked = true;
  for (const AllowedPair& p : fewer.allowed_pairs()) hand_column_checked &= !(p.a == "column" && p.b == "hand");
  EXPECT_TRUE(hand_column_checked);
}

}  // namespace
}  // namespace cellplan
