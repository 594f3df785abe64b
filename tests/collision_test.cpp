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

/// Touching is the collision: the geometry tests below measure exact contact, not the
/// default safety distance.
CollisionOptions touching() {
  CollisionOptions o;
  o.clearance = 0.0;
  return o;
}

TEST(CollisionScene, SliderDistancesAreExact) {
  const Robot r = robot(kSlider, "cart");
  // Obstacle face at x = 0.9; the cube's face at q + 0.02: distance 0.88 − q.
  const CollisionScene scene(r.model, r.group, {box("wall", {0.2, 1, 1}, {1.0, 0, 0})}, touching());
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
  const CollisionScene scene(r.model, r.group, {box("foil", {0.001, 1, 1}, {0.33, 0, 0})}, touching());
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
  const CollisionScene scene(r.model, r.group, {box("post", {0.002, 0.002, 1}, {0.4, 0, 0})}, touching());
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
  const CollisionScene low(r.model, r.group, {box("post", {0.002, 0.002, 0.1}, {0.4, 0, -0.07})}, touching());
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

TEST(CollisionScene, ObjectsKeepTheDefaultSafetyDistanceLinksTheirOwn) {
  // Two slides in series along x: the second cart moves against the base's cube (a self
  // pair: two movable joints between them) and against a wall at x = 0.9.
  const char* two_slides = R"(<?xml version="1.0"?>
<robot name="slides"><link name="base"><collision><geometry><box size="0.04 0.04 0.04"/></geometry></collision></link>
  <joint name="x1" type="prismatic"><parent link="base"/><child link="c1"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <link name="c1"/>
  <joint name="x2" type="prismatic"><parent link="c1"/><child link="c2"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" velocity="1" effort="1"/></joint>
  <link name="c2"><collision><geometry><box size="0.04 0.04 0.04"/></geometry></collision></link>
</robot>)";
  const Robot r = robot(two_slides, "c2");
  const std::vector<WorldObject> wall{box("wall", {0.2, 1, 1}, {1.0, 0, 0})};
  const CollisionOptions defaults;
  EXPECT_EQ(defaults.clearance, 0.01);
  EXPECT_EQ(defaults.self_clearance, 0.0);
  const CollisionScene scene(r.model, r.group, wall, defaults);
  CollisionChecker checker(scene);
  const Eigen::Vector2d near_base(0.044, 0.0), near_wall(0.436, 0.44), nine_mm(0.871, 0.0), eleven_mm(0.869, 0.0);
  // 4 mm from the base's cube: links may come that close by default.
  EXPECT_FALSE(checker.check_configuration(near_base).collision);
  EXPECT_NEAR(checker.proximity(near_base).distance, 0.004, 1e-9);
  EXPECT_EQ(checker.proximity(near_base).clearance, 0.0);
  // 4 and 9 mm from the wall: closer than 10 mm is a collision; 11 mm is not.
  const ContactReport w = checker.check_configuration(near_wall);
  EXPECT_TRUE(w.collision);
  EXPECT_EQ(w.body_b, "wall");
  EXPECT_EQ(w.clearance, 0.01);
  EXPECT_TRUE(checker.check_configuration(nine_mm).collision);
  EXPECT_FALSE(checker.check_configuration(eleven_mm).collision);
  // A motion towards the wall stops where it is 10 mm away.
  const MotionReport m = checker.check_motion(Eigen::Vector2d(0.2, 0.0), nine_mm);
  EXPECT_FALSE(m.feasible);
  EXPECT_NEAR(0.2 + m.s_blocked * 0.671, 0.870, 1e-4);
  // Its record of the closest approach per pair, to within 0.5 mm: the wall at the end.
  const Eigen::Vector2d from(0.2, 0.0), dq = eleven_mm - from;
  const MotionReport free = checker.check_path([&](double s) -> Eigen::VectorXd { return from + s * dq; }, dq.cwiseAbs(),
                                               Holding{}, 0.0005);
  ASSERT_TRUE(free.feasible);
  bool saw_wall = false;
  for (const Approach& a : free.approaches) {
    if (a.contact.body_b == "wall") {
      saw_wall = true;
      EXPECT_NEAR(a.contact.distance, 0.011, 1e-6);
      EXPECT_EQ(a.contact.clearance, 0.01);
    }
  }
  EXPECT_TRUE(saw_wall);
  // planner.collision.self_clearance: links keep 5 mm.
  CollisionOptions self5 = defaults;
  self5.self_clearance = 0.005;
  const CollisionScene strict(r.model, r.group, wall, self5);
  CollisionChecker cs(strict);
  const ContactReport b = cs.check_configuration(near_base);
  EXPECT_TRUE(b.collision);
  EXPECT_EQ(b.clearance, 0.005);
  EXPECT_EQ(b.body_a, "base");
}

TEST(CollisionScene, ApproachesAreRecordedToTheirResolution) {
  // The bar sweeps over a post 15 mm below it: the closest approach is mid-motion, where
  // nothing is measured unless the check records approaches.
  const Robot r = robot(kArm, "bar");
  const CollisionScene scene(r.model, r.group, {box("post", {0.002, 0.002, 0.1}, {0.4, 0, -0.065})}, CollisionOptions{});
  CollisionChecker checker(scene);
  const Eigen::VectorXd from = q1(-0.5), dq = q1(1.0);
  const auto q_of_s = [&](double s) -> Eigen::VectorXd { return from + s * dq; };
  double truth = HUGE_VAL;
  for (int i = 0; i <= 20000; ++i) truth = std::min(truth, checker.proximity(q_of_s(i / 20000.0)).distance);
  EXPECT_NEAR(truth, 0.005, 1e-4);  // the post's top at z = −0.015, the bar's bottom at −0.01
  for (double resolution : {0.002, 0.0005}) {
    const MotionReport m = checker.check_path(q_of_s, dq.cwiseAbs(), Holding{}, resolution);
    ASSERT_FALSE(m.feasible);  // 5 mm is inside the 10 mm default
    ASSERT_EQ(m.approaches.size(), 1u);
    EXPECT_GE(m.approaches[0].contact.distance, truth - 1e-9);
  }
  CollisionOptions touching_ok;
  touching_ok.clearance = 0.004;  // a 5 mm pass is allowed; the band is 8 mm
  const CollisionScene loose(r.model, r.group, {box("post", {0.002, 0.002, 0.1}, {0.4, 0, -0.065})}, touching_ok);
  CollisionChecker cl(loose);
  for (double resolution : {0.002, 0.0005}) {
    const MotionReport m = cl.check_path(q_of_s, dq.cwiseAbs(), Holding{}, resolution);
    ASSERT_TRUE(m.feasible);
    ASSERT_EQ(m.approaches.size(), 1u);
    EXPECT_GE(m.approaches[0].contact.distance, truth - 1e-9);
    EXPECT_LE(m.approaches[0].contact.distance, truth + resolution) << resolution;
  }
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
