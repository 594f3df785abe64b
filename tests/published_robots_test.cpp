// Robots as their makers publish them (tests/data/robots/: ur_description's UR5e and
// kuka_kr6_support's KR 6 R900 sixx, their .xacro files, YAML and collision meshes as
// published): expanded by xacro-parser, the analytic solvers' parameters and frames
// derived from the URDF, each configuration checked by KDL's forward kinematics.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

#include <cstdlib>
#include <gtest/gtest.h>
#include <kdl/chainfksolverpos_recursive.hpp>

#include "cellplan/cell_loader.h"
#include "cellplan/error.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/ik_all_solutions.h"
#include "cellplan/ik_solver.h"
#include "cellplan/pipeline.h"
#include "cellplan/random.h"
#include "cellplan/urdf_loader.h"
#include "cellplan/xacro.h"
#include "kdl_support.h"
#include "test_support.h"

namespace cellplan {
namespace {

using namespace cellplan::testing;

const std::string kRobots = "tests/data/robots/";

/// The guided frame's pose by KDL along the group's chain (independent of cellplan's kinematics).
Pose kdl_flange(const Cell& cell, const Eigen::VectorXd& q) {
  const KDL::Chain chain = testing::to_kdl(cell.robot, cell.group);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray jq(chain.getNrOfJoints());
  for (int i = 0; i < q.size(); ++i) jq(static_cast<unsigned>(i)) = q[i];
  KDL::Frame f;
  EXPECT_GE(fk.JntToCart(jq, f), 0);
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = f.p[r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = f.M(r, c);
  }
  return X;
}

/// Every configuration of every support point reaches its pose by KDL's kinematics to 1e-6.
void expect_configurations_reach_their_poses(const Cell& cell, const Plan& plan) {
  int checked = 0;
  for (const SupportPointResult& p : plan.points) {
    ASSERT_TRUE(p.point.target.R_WT.has_value());
    for (const Configuration& c : p.ik.configurations) {
      const Pose X = kdl_flange(cell, c.q);  // the model's tree holds the base pose and the tool
      EXPECT_LT((X.translation() - p.point.target.p_WT).norm(), 1e-6) << p.point.label;
      EXPECT_LT((X.linear() - *p.point.target.R_WT).cwiseAbs().maxCoeff(), 1e-6) << p.point.label;
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

/// Poses of sampled configurations: each is among the closed form's solutions, and
/// every solution reaches the pose by KDL.
void expect_every_pose_solved(const Cell& cell, std::uint64_t seed) {
  Rng rng(seed);
  IkOptions options;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd q(6);
    for (int a = 0; a < 6; ++a) q[a] = rng.uniform(std::max(cell.group.limits.lower()[a], -M_PI), std::min(cell.group.limits.upper()[a], M_PI));
    const Pose X = tool_pose(cell.robot, cell.group, q);
    PoseTarget target;
    target.p_WT = X.translation();
    target.R_WT = X.linear();
    const IkResult r = cell.ik_solver->solve(cell.robot, cell.group, target, options, {}, rng);
    bool found = false;
    for (const Configuration& s : r.configurations) {
      const Pose Y = kdl_flange(cell, s.q);
      EXPECT_LT((Y.matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-6);
      found = found || (s.q - q).cwiseAbs().maxCoeff() < 1e-6;
    }
    EXPECT_TRUE(found) << "trial " << trial;
  }
}

TEST(PublishedRobots, Ur5eFromItsXacroPlansWithUrParametersAndFramesDerivedFromTheUrdf) {
  const Cell cell = load_cell(source_path(kRobots + "cells/ur5e_xacro_pick_place.yaml"));
  // The expansion read the xacro, its includes and ur_description's YAML files.
  EXPECT_GE(cell.description_files.size(), 8u);
  EXPECT_EQ(cell.group.dof(), 6);
  // The YAML's !degrees 180 (shoulder_pan max_velocity) and its effort.
  EXPECT_NEAR(cell.group.limits.velocity()[0], M_PI, 1e-12);
  EXPECT_EQ(cell.group.limits.names()[0], "shoulder_pan_joint");
  EXPECT_NEAR(cell.group.limits.effort()[0], 150, 1e-12);
  const auto* ur = dynamic_cast<const UrIkSolver*>(cell.ik_solver.get());
  ASSERT_NE(ur, nullptr) << cell.ik_solver->name();
  // The UR5e data sheet's DH parameters, and ur_description's base_link turned by π
  // about axis 1 against the controller's base.
  const UrParameters& u = ur->parameters();
  EXPECT_NEAR(u.d1, 0.1625, 1e-9);
  EXPECT_NEAR(u.a2, -0.425, 1e-9);
  EXPECT_NEAR(u.a3, -0.3922, 1e-9);
  EXPECT_NEAR(u.d4, 0.1333, 1e-9);
  EXPECT_NEAR(u.d5, 0.0997, 1e-9);
  EXPECT_NEAR(u.d6, 0.0996, 1e-9);
  EXPECT_NEAR(Eigen::AngleAxisd(ur->frames().X_BS.linear()).angle(), M_PI, 1e-9);
  EXPECT_LT(ur->frames().X_EF.matrix().cwiseAbs().maxCoeff() - 1, 1e-9);

  const Plan plan = plan_with_checks(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.front());
  expect_configurations_reach_their_poses(cell, plan);
  // The closed form gives every branch within the narrowed ranges: more than one per point.
  for (const SupportPointResult& p : plan.points) EXPECT_GE(p.ik.configurations.size(), 2u) << p.point.label;
}

TEST(PublishedRobots, Kr6FromItsXacroSolvesEveryPoseWithOpwParametersDerivedFromTheUrdf) {
  const Cell cell = load_cell(source_path(kRobots + "cells/kr6r900_xacro_pick_place.yaml"));
  const auto* opw = dynamic_cast<const OpwIkSolver*>(cell.ik_solver.get());
  ASSERT_NE(opw, nullptr) << cell.ik_solver->name();
  // kuka_kr6_support's own opw_parameters for the R900 sixx: c2 0.455, c3 0.420.
  EXPECT_NEAR(opw->parameters().c2, 0.455, 1e-9);
  EXPECT_NEAR(opw->parameters().c3, 0.420, 1e-9);
  EXPECT_TRUE(opw->frames().identity());
  expect_every_pose_solved(cell, 7);
}

TEST(PublishedRobots, AFlangeLinkThatIsNotTheOpwFlangeIsSolvedThroughFixedFrames) {
  // The KR 6's last link (link_6: x along the last axis, tool0 turned by π/2 from it) as
  // the flange, as a package without tool0 leaves it.
  const std::string dir = make_temp_dir();
  std::string text = read_file(source_path(kRobots + "cells/kr6r900_xacro_pick_place.yaml"));
  text = std::regex_replace(text, std::regex("\\.\\./kuka_kr6_support"), source_path(kRobots + "kuka_kr6_support"));
  std::ofstream(dir + "/link6.yaml") << std::regex_replace(text, std::regex("tool_link: tool0"), "tool_link: link_6");
  const Cell cell = load_cell(dir + "/link6.yaml");
  const auto* opw = dynamic_cast<const OpwIkSolver*>(cell.ik_solver.get());
  ASSERT_NE(opw, nullptr) << cell.ik_solver->name();
  EXPECT_FALSE(opw->frames().identity());
  EXPECT_NEAR(opw->parameters().c2, 0.455, 1e-9);
  expect_every_pose_solved(cell, 8);
}

TEST(PublishedRobots, AChainThatIsNoUrArmIsRefusedNamingTheTestThatFailed) {
  const std::string dir = make_temp_dir();
  std::string text = read_file(source_path(kRobots + "cells/kr6r900_xacro_pick_place.yaml"));
  const std::string from = "ik: {solver: opw}";
  text.replace(text.find(from), from.size(), "ik: {solver: ur}");
  text = std::regex_replace(text, std::regex("\\.\\./kuka_kr6_support"), source_path(kRobots + "kuka_kr6_support"));
  std::ofstream(dir + "/kr6.yaml") << text;
  try {
    (void)load_cell(dir + "/kr6.yaml");
    FAIL() << "loaded";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.field(), "robot.ik");
    EXPECT_NE(what.find("axes 3 and 4 are not parallel"), std::string::npos) << what;
    EXPECT_NE(what.find("solver: numeric"), std::string::npos) << what;
  }
}


/// ur_description copied into a fresh folder (its meshes with it), for breaking it.
std::string copy_of_ur_description() {
  const std::string dir = make_temp_dir();
  std::filesystem::copy(source_path(kRobots + "ur_description"), dir + "/ur_description", std::filesystem::copy_options::recursive);
  return dir + "/ur_description";
}

void replace_in(const std::string& file, const std::string& from, const std::string& to) {
  std::string text = read_file(file);
  ASSERT_NE(text.find(from), std::string::npos) << from;
  text.replace(text.find(from), from.size(), to);
  std::ofstream(file) << text;
}

TEST(Xacro, AnErrorNamesTheXacroFileAndLineWhereItStands) {
  const std::string pkg = copy_of_ur_description();
  replace_in(pkg + "/urdf/inc/ur_common.xacro", "sec_limits['shoulder_pan']['min_position']", "sec_limits['shoulder_pan']['min_pos']");
  try {
    (void)load_robot_description(pkg + "/urdf/ur5e.xacro");
    FAIL() << "expanded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), pkg + "/urdf/inc/ur_common.xacro") << e.what();
    EXPECT_EQ(e.line(), 46) << e.what();
    EXPECT_EQ(e.field(), "xacro");
    // The expression as the file writes it, and what is wrong with it.
    EXPECT_NE(std::string(e.what()).find("sec_limits['shoulder_pan']['min_pos']"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no key"), std::string::npos) << e.what();
  }
  // An unknown macro, at the line that calls it; the command line says the same, exit 2.
  const std::string top = pkg + "/urdf/ur5e.xacro";
  std::ofstream(pkg + "/urdf/typo.xacro") << std::regex_replace(read_file(top), std::regex("xacro:ur5e_robot "), "xacro:ur5e_robt ");
  std::string out;
  EXPECT_EQ(run_command(std::string(CELLPLAN_BINARY) + " urdf " + pkg + "/urdf/typo.xacro", &out), 2) << out;
  EXPECT_NE(out.find(pkg + "/urdf/typo.xacro:21: xacro: Cannot find macro \"ur5e_robt\""), std::string::npos) << out;
}

TEST(Xacro, AnExpansionIsKeptWhileEveryFileItReadIsUnchanged) {
  const std::string cache = make_temp_dir();
  const char* before = std::getenv("CELLPLAN_CACHE_DIR");
  const std::string saved = before ? before : "";
  ::setenv("CELLPLAN_CACHE_DIR", cache.c_str(), 1);
  const std::string pkg = copy_of_ur_description();
  const std::string top = pkg + "/urdf/ur5e.xacro";
  const ExpandedDescription fresh = expand_xacro(top);
  EXPECT_FALSE(fresh.from_cache);
  const ExpandedDescription again = expand_xacro(top);
  EXPECT_TRUE(again.from_cache);
  EXPECT_EQ(again.text, fresh.text);
  EXPECT_EQ(again.files, fresh.files);
  EXPECT_GT(fresh.files.size(), 3u);  // the xacro, its includes and UR's yaml files
  // Another argument is another expansion.
  EXPECT_FALSE(expand_xacro(top, {{"name", "other"}}).from_cache);
  // A file the expansion read (not the xacro itself) changed: expanded anew, and the
  // change is in the URDF.
  replace_in(pkg + "/config/ur5e/physical_parameters.yaml", "upper_arm_mass: 8.3930", "upper_arm_mass: 8.5");
  const ExpandedDescription changed = expand_xacro(top);
  EXPECT_FALSE(changed.from_cache);
  EXPECT_NE(changed.text, fresh.text);
  EXPECT_NE(changed.text.find("value=\"8.5\""), std::string::npos);
  EXPECT_TRUE(expand_xacro(top).from_cache);
  // A damaged entry is not read, and is written anew.
  for (const auto& f : std::filesystem::directory_iterator(cache + "/xacro")) {
    std::ofstream(f.path(), std::ios::trunc) << "{\"version\": \"cellplan-xacro-1\", \"urdf\": ";
  }
  const ExpandedDescription repaired = expand_xacro(top);
  EXPECT_FALSE(repaired.from_cache);
  EXPECT_EQ(repaired.text, changed.text);
  EXPECT_TRUE(expand_xacro(top).from_cache);
  // A broken file read by the expansion is no cached success: it fails, each time.
  replace_in(pkg + "/urdf/inc/ur_common.xacro", "sec_limits['shoulder_pan']['min_position']", "sec_limits['shoulder_pan']['min_pos']");
  for (int i = 0; i < 2; ++i) EXPECT_THROW((void)expand_xacro(top), InputError) << i;
  if (before) {
    ::setenv("CELLPLAN_CACHE_DIR", saved.c_str(), 1);
  } else {
    ::unsetenv("CELLPLAN_CACHE_DIR");
  }
}

TEST(Xacro, ReadsNoFileOutsideTheDescriptionsPackagesAndFolder) {
  const std::string pkg = copy_of_ur_description();
  const std::string outside = make_temp_dir() + "/secret.xacro";
  std::ofstream(outside) << "<robot xmlns:xacro=\"http://wiki.ros.org/xacro\"><link name=\"secret\"/></robot>\n";
  replace_in(pkg + "/urdf/ur5e.xacro", "$(find ur_description)/urdf/inc/ur5e_macro.xacro", outside);
  try {
    (void)load_robot_description(pkg + "/urdf/ur5e.xacro");
    FAIL() << "expanded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 20) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the folders a description may read"), std::string::npos) << e.what();
  }
  // A package that is nowhere: named, with where it was looked for.
  std::ofstream(make_temp_dir() + "/x.xacro");
  const std::string lone = make_temp_dir() + "/lone.xacro";
  std::ofstream(lone) << "<robot xmlns:xacro=\"http://wiki.ros.org/xacro\" name=\"r\">\n"
                         "  <xacro:include filename=\"$(find no_such_pkg)/urdf/x.xacro\"/>\n</robot>\n";
  try {
    (void)load_robot_description(lone);
    FAIL() << "expanded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("package 'no_such_pkg' not found"), std::string::npos) << e.what();
  }
}

TEST(Xacro, ArgumentsReachTheExpansionAndUrdfPrintsIt) {
  const std::string dir = make_temp_dir();
  std::ofstream(dir + "/arm.urdf.xacro")
      << "<?xml version=\"1.0\"?>\n<robot xmlns:xacro=\"http://wiki.ros.org/xacro\" name=\"arm\">\n"
         "  <xacro:arg name=\"prefix\" default=\"left_\"/>\n  <xacro:property name=\"p\" value=\"$(arg prefix)\"/>\n"
         "  <xacro:macro name=\"arm\" params=\"prefix length:=0.5\">\n"
         "    <link name=\"${prefix}base\"/>\n    <link name=\"${prefix}tip\"/>\n"
         "    <joint name=\"${prefix}j1\" type=\"revolute\"><parent link=\"${prefix}base\"/><child link=\"${prefix}tip\"/>\n"
         "      <origin xyz=\"0 0 ${length}\" rpy=\"0 0 ${radians(90)}\"/><axis xyz=\"0 0 1\"/>\n"
         "      <limit lower=\"${-pi/2}\" upper=\"${pi/2}\" effort=\"10\" velocity=\"1\"/></joint>\n"
         "  </xacro:macro>\n  <xacro:arm prefix=\"${p}\" length=\"0.25\"/>\n</robot>\n";
  const RobotModel left = load_robot_description(dir + "/arm.urdf.xacro");
  EXPECT_GE(left.link_index("left_tip"), 0);
  const RobotModel right = load_robot_description(dir + "/arm.urdf.xacro", {{"prefix", "right_"}});
  ASSERT_GE(right.link_index("right_tip"), 0);
  ASSERT_EQ(right.joints.size(), 1u);
  EXPECT_NEAR(right.joints[0].X_PJ.translation().z(), 0.25, 1e-15);
  EXPECT_NEAR(Eigen::AngleAxisd(right.joints[0].X_PJ.linear()).angle(), M_PI / 2, 1e-12);
  // The command line prints the same expansion; --arg passes an argument.
  std::string out;
  ASSERT_EQ(run_command(std::string(CELLPLAN_BINARY) + " urdf " + dir + "/arm.urdf.xacro --arg prefix:=right_ 2>/dev/null", &out), 0) << out;
  EXPECT_EQ(out, expand_xacro(dir + "/arm.urdf.xacro", {{"prefix", "right_"}}).text);
  // A cell passes robot.xacro_args; on a plain URDF they are refused at their line.
  const std::string cell = dir + "/cell.yaml";
  std::ofstream(cell) << "cellplan: 1\nrobot:\n  urdf: arm.urdf.xacro\n  xacro_args: {prefix: right_}\n  tool_link: right_tip\n"
                         "task:\n  coordinates: cartesian\n  orientation: none\n  points:\n    - {x: 0, y: 0, z: 0.25}\n";
  ASSERT_EQ(run_command(std::string(CELLPLAN_BINARY) + " urdf " + cell + " 2>/dev/null", &out), 0) << out;
  EXPECT_NE(out.find("<link name=\"right_tip\"/>"), std::string::npos) << out;
  std::ofstream(dir + "/arm.urdf") << expand_xacro(dir + "/arm.urdf.xacro").text;
  std::ofstream(dir + "/plain.yaml") << std::regex_replace(read_file(cell), std::regex("arm.urdf.xacro"), "arm.urdf");
  try {
    (void)load_cell(dir + "/plain.yaml");
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robot.xacro_args");
    EXPECT_EQ(e.line(), 4);
  }
}


// ---- seven joints: the self-motion sampled (planner.ik.redundancy) ----

TEST(Redundancy, ASevenJointArmsConfigurationsLieAtEvenlySpacedValuesOfItsParameterJoint) {
  // kuka_lbr_iiwa_support's own URDF (the one it generates from its xacro).
  const RobotModel model = load_urdf(source_path(kRobots + "kuka_lbr_iiwa_support/urdf/lbr_iiwa_14_r820.urdf"));
  const PlanningGroup group = *make_planning_group(model, "tool0");
  ASSERT_EQ(group.dof(), 7);
  IkOptions options;
  options.redundancy_samples = 16;
  options.redundancy_joint = 2;
  const double lo = group.limits.lower()[2], hi = group.limits.upper()[2], spacing = (hi - lo) / 16;
  Rng rng(11), search_rng(12);
  std::vector<Eigen::VectorXd> seeds;
  for (int trial = 0; trial < 12; ++trial) {
    Eigen::VectorXd q(7);
    for (int a = 0; a < 7; ++a) q[a] = rng.uniform(0.8 * group.limits.lower()[a], 0.8 * group.limits.upper()[a]);
    const Pose X = tool_pose(model, group, q);
    PoseTarget target;
    target.p_WT = X.translation();
    target.R_WT = X.linear();
    // Every other trial continues from the last one's configurations (the seeds ELMO
    // passes from the previous support point).
    const IkResult r = ik_all_solutions(model, group, target, options, trial % 2 ? seeds : std::vector<Eigen::VectorXd>{}, search_rng);
    ASSERT_FALSE(r.configurations.empty()) << "trial " << trial;
    // Bounded: at most samples × the 16 branches a six-joint chain can have.
    EXPECT_LE(r.configurations.size(), 16u * 16u);
    std::set<int> values;
    for (const Configuration& c : r.configurations) {
      const double k = (c.q[2] - lo) / spacing - 0.5;
      EXPECT_NEAR(k, std::round(k), 1e-9) << "q3 = " << c.q[2] << " is not a sample value";
      values.insert(static_cast<int>(std::round(k)));
      const Pose Y = tool_pose(model, group, c.q);
      EXPECT_LT((Y.matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-9);
      for (int a = 0; a < 7; ++a) {
        EXPECT_GE(c.q[a], group.limits.lower()[a]);
        EXPECT_LE(c.q[a], group.limits.upper()[a]);
      }
    }
    // The curve is sampled along its length, not at one place.
    EXPECT_GE(values.size(), 4u) << "trial " << trial;
    seeds.clear();
    for (const Configuration& c : r.configurations) seeds.push_back(c.q);
  }
  // Without sampling the same search returns the distinct zeros the starts reached: no
  // two on one grid.
  options.redundancy_samples = 0;
  Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  const Pose X = tool_pose(model, group, q);
  PoseTarget target{X.translation(), Eigen::Matrix3d(X.linear())};
  EXPECT_FALSE(ik_all_solutions(model, group, target, options, {}, search_rng).configurations.empty());
}

TEST(Redundancy, TheIiwaFromItsXacroPlansAPickAndPlaceWithSampledConfigurations) {
  const Cell cell = load_cell(source_path(kRobots + "cells/iiwa14_xacro_pick_place.yaml"));
  EXPECT_EQ(cell.planner.ik.redundancy_samples, kDefaultRedundancySamples);
  EXPECT_EQ(cell.planner.ik.redundancy_joint, 2);
  const Plan plan = plan_with_checks(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.front());
  expect_configurations_reach_their_poses(cell, plan);
  for (const SupportPointResult& p : plan.points) {
    EXPECT_GE(p.ik.configurations.size(), 2u) << p.point.label;
    EXPECT_LE(p.ik.configurations.size(), static_cast<std::size_t>(16 * kDefaultRedundancySamples)) << p.point.label;
  }
}

TEST(Redundancy, TheXacroExpandsToThePackagesOwnUrdf) {
  // kuka_lbr_iiwa_support ships the URDF ROS's xacro made of its xacro: xacro-parser's
  // expansion gives the same robot.
  const RobotModel x = load_robot_description(source_path(kRobots + "kuka_lbr_iiwa_support/urdf/lbr_iiwa_14_r820.xacro"));
  const RobotModel u = load_urdf(source_path(kRobots + "kuka_lbr_iiwa_support/urdf/lbr_iiwa_14_r820.urdf"));
  ASSERT_EQ(x.joints.size(), u.joints.size());
  ASSERT_EQ(x.links.size(), u.links.size());
  for (std::size_t j = 0; j < x.joints.size(); ++j) {
    const Joint& a = x.joints[j];
    const Joint& b = u.joints[j];  // both in the same breadth-first order from the root
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.type, b.type) << a.name;
    EXPECT_LT((a.X_PJ.matrix() - b.X_PJ.matrix()).cwiseAbs().maxCoeff(), 1e-12) << a.name;
    EXPECT_LT((a.axis - b.axis).norm(), 1e-12) << a.name;
  }
  EXPECT_EQ(x.limits.names(), u.limits.names());
  EXPECT_EQ(x.limits.lower(), u.limits.lower());
  EXPECT_EQ(x.limits.upper(), u.limits.upper());
  EXPECT_EQ(x.limits.velocity(), u.limits.velocity());
  for (const Link& l : x.links) {
    const int k = u.link_index(l.name);
    ASSERT_GE(k, 0) << l.name;
    ASSERT_EQ(l.collision.size(), u.links[static_cast<std::size_t>(k)].collision.size()) << l.name;
    for (std::size_t g = 0; g < l.collision.size(); ++g) EXPECT_EQ(l.collision[g].mesh_path, u.links[static_cast<std::size_t>(k)].collision[g].mesh_path);
  }
}


TEST(Redundancy, TheCellSaysHowManySamplesAndWhichJointAndIsCheckedAtItsLine) {
  const std::string dir = make_temp_dir();
  const std::string text = std::regex_replace(read_file(source_path(kRobots + "cells/iiwa14_xacro_pick_place.yaml")),
                                              std::regex("\\.\\./kuka_lbr_iiwa_support"), source_path(kRobots + "kuka_lbr_iiwa_support"));
  const auto with = [&](const std::string& ik) {
    std::ofstream(dir + "/c.yaml") << std::regex_replace(text, std::regex("  metric: time\n"), "  metric: time\n  ik: " + ik + "\n");
    return dir + "/c.yaml";
  };
  const Cell c = load_cell(with("{redundancy: {samples: 8, parameter: joint joint_a7}}"));
  EXPECT_EQ(c.planner.ik.redundancy_samples, 8);
  EXPECT_EQ(c.planner.ik.redundancy_joint, 6);
  EXPECT_EQ(load_cell(with("{redundancy: {samples: 0}}")).planner.ik.redundancy_samples, 0);
  const auto refused = [&](const std::string& ik, const std::string& field, const std::string& says) {
    try {
      (void)load_cell(with(ik));
      ADD_FAILURE() << ik;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_GT(e.line(), 0) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused("{redundancy: {parameter: joint elbow}}", "planner.ik.redundancy.parameter", "joint_a1, joint_a2");
  refused("{redundancy: {parameter: arm_angle}}", "planner.ik.redundancy.parameter", "expected joint NAME");
  refused("{redundancy: {samples: -1}}", "planner.ik.redundancy.samples", "");
  refused("{redundancy: {density: 3}}", "planner.ik.redundancy.density", "unknown");
  // A six-joint arm has nothing to sample.
  std::string kr6 = read_file(source_path(kRobots + "cells/kr6r900_xacro_pick_place.yaml"));
  kr6 = std::regex_replace(kr6, std::regex("\\.\\./kuka_kr6_support"), source_path(kRobots + "kuka_kr6_support"));
  std::ofstream(dir + "/kr6.yaml") << std::regex_replace(kr6, std::regex("  metric: time\n"), "  metric: time\n  ik: {redundancy: {samples: 8}}\n");
  try {
    (void)load_cell(dir + "/kr6.yaml");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "planner.ik.redundancy") << e.what();
    EXPECT_NE(std::string(e.what()).find("this chain has 6 joints"), std::string::npos) << e.what();
  }
}


// ---- robot.dynamics: masses and efforts where the URDF gives none ----

TEST(RobotDynamics, AFileSuppliesTheMassesAndEffortsTheUrdfLacksAndThePlanSaysWhich) {
  const std::string dir = make_temp_dir();
  std::string text = read_file(source_path(kRobots + "cells/iiwa14_xacro_pick_place.yaml"));
  text = std::regex_replace(text, std::regex("\\.\\./kuka_lbr_iiwa_support"), source_path(kRobots + "kuka_lbr_iiwa_support"));
  const std::string with = std::regex_replace(text, std::regex("  tool_link: tool0\n"),
                                              "  tool_link: tool0\n  dynamics: " + source_path(kRobots + "cells/iiwa14_dynamics.yaml") + "\n");
  std::ofstream(dir + "/with.yaml") << with;
  std::ofstream(dir + "/without.yaml") << text;
  const Cell plain = load_cell(dir + "/without.yaml");
  EXPECT_FALSE(plain.robot.dynamics_known);
  EXPECT_EQ(plain.link_dynamics_source.at("link_1"), "none");
  EXPECT_EQ(plain.joint_effort_source.at("joint_a1"), "none");
  const Cell cell = load_cell(dir + "/with.yaml");
  EXPECT_TRUE(cell.robot.dynamics_known);
  EXPECT_EQ(cell.link_dynamics_source.size(), 7u);
  for (const auto& [link, source] : cell.link_dynamics_source) EXPECT_EQ(source, "dynamics file") << link;
  for (const auto& [joint, source] : cell.joint_effort_source) EXPECT_EQ(source, "dynamics file") << joint;
  EXPECT_EQ(cell.group.limits.effort()[0], 320);
  EXPECT_EQ(cell.group.limits.effort()[6], 40);
  const Link& l2 = cell.robot.links[static_cast<std::size_t>(cell.robot.link_index("link_2"))];
  EXPECT_EQ(l2.inertial.mass, 4.0);
  EXPECT_NEAR(l2.inertial.p_LCom.y(), 0.059, 1e-15);
  EXPECT_NEAR(l2.inertial.I_Com_L(1, 1), 0.018, 1e-15);
  // No "unknown effort" or "no <inertial>" warning is left.
  for (const std::string& w : cell.robot.warnings) {
    EXPECT_EQ(w.find("effort=\"0\""), std::string::npos) << w;
    EXPECT_EQ(w.find("no <inertial>"), std::string::npos) << w;
  }
  // The torque limits are the file's efforts (the URDF's route: effort over gear ratio 1).
  ASSERT_TRUE(cell.planner.dynamics.drive_moment_limits.has_value());
  EXPECT_EQ((*cell.planner.dynamics.drive_moment_limits)[2], 176);

  // A link the URDF lacks, and an inertia no body has: the file's line and field.
  const auto refused = [&](const std::string& from, const std::string& to, const std::string& field, int line, const std::string& says) {
    std::string d = read_file(source_path(kRobots + "cells/iiwa14_dynamics.yaml"));
    ASSERT_NE(d.find(from), std::string::npos) << from;
    d.replace(d.find(from), from.size(), to);
    std::ofstream(dir + "/bad_dynamics.yaml") << d;
    std::ofstream(dir + "/bad.yaml") << std::regex_replace(with, std::regex("dynamics: .*\n"), "dynamics: bad_dynamics.yaml\n");
    try {
      (void)load_cell(dir + "/bad.yaml");
      ADD_FAILURE() << to;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir + "/bad_dynamics.yaml") << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  refused("  link_7:", "  link_8:", "links.link_8", 14, "has no link 'link_8'");
  refused("inertia: [0.10, 0.09, 0.02", "inertia: [0.10, 0.01, 0.02", "links.link_1.inertia", 8, "triangle inequality");
  refused("joint_a7: {effort: 40}", "joint_a7: {effort: -40}", "joints.joint_a7.effort", 22, "from 0 to");
  refused("  link_1: {mass: 4.0,", "  link_1: {weight: 4.0,", "links.link_1.weight", 8, "unknown key");
}

}  // namespace
}  // namespace cellplan
