// The cell model around the robot: its base pose in the world and the tool with its TCP,
// geometry and mass. Invariants: a rigid motion of the whole cell changes no joint value
// and no time; the TCP reaches every target with every solution (analytic and numeric);
// the tool's geometry collides and its mass weighs (against KDL with the tool lumped on).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include "cellplan/cell_loader.h"
#include "cellplan/check_report.h"
#include "cellplan/collision_scene.h"
#include "cellplan/dynamics.h"
#include "cellplan/error.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/plan_output.h"
#include "cellplan/random.h"
#include "cellplan/pipeline.h"
#include "cellplan/support_curve_proposal.h"
#include "cellplan/candidates.h"
#include "cellplan/timing.h"
#include "cellplan/urdf_loader.h"
#include "kdl_support.h"
#include "test_support.h"

namespace cellplan {
namespace {

const char* kKukaOpw = "{solver: opw, a1: 0.025, a2: -0.035, b: 0, c1: 0.400, c2: 0.315, c3: 0.365, c4: 0.080, "
                       "offsets: [0, -1.5707963267948966, 0, 0, 0, 0], signs: [-1, 1, 1, -1, 1, -1]}";

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}
std::string vec3(const Eigen::Vector3d& v) { return "[" + fmt(v.x()) + ", " + fmt(v.y()) + ", " + fmt(v.z()) + "]"; }

Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) { return rpy_from_rotation(R); }
std::string pose_yaml(const Pose& X) { return "{xyz: " + vec3(X.translation()) + ", rpy: " + vec3(rpy_of(X.linear())) + "}"; }

std::string write_cell(const std::string& name, const std::string& text) {
  static const std::string dir = testing::make_temp_dir();
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}
Cell load_text(const std::string& name, const std::string& text) { return load_cell(write_cell(name, text)); }

/// A KR 6 cell seen from a world in which the robot's base sits at X_WB: the task's poses,
/// the objects and gravity are moved with it (so the cell is the same cell).
struct Kr6Task {
  std::vector<Pose> points;  ///< in the base frame
  std::string ik = kKukaOpw;
  std::string tool;          ///< the tool: block, or empty for tool_link: tool0
  Pose obstacle = Pose(Eigen::Translation3d(0.45, 0.25, 0.1));
  Eigen::Vector3d obstacle_size{0.1, 0.1, 0.2};
};

std::string kr6_cell(const Kr6Task& task, const Pose& X_WB) {
  std::string s = "cellplan: 1\nrobot:\n  urdf: " + testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf") + "\n";
  s += task.tool.empty() ? "  tool_link: tool0\n" : "";
  s += "  ik: " + task.ik + "\n";
  if (!X_WB.isApprox(Pose::Identity(), 0.0)) s += "  pose: " + pose_yaml(X_WB) + "\n";
  s += task.tool;
  s += "objects:\n  - {name: block, box: " + vec3(task.obstacle_size) + ", pose: " + pose_yaml(X_WB * task.obstacle) + "}\n";
  s += "task:\n  coordinates: cartesian\n  orientation: rpy\n  points:\n";
  for (const Pose& P : task.points) {
    const Pose Q = X_WB * P;
    s += "    - {x: " + fmt(Q.translation().x()) + ", y: " + fmt(Q.translation().y()) + ", z: " + fmt(Q.translation().z()) +
         ", rpy: " + vec3(rpy_of(Q.linear())) + "}\n";
  }
  s += "planner:\n  seed: 3\n  acceleration_limits: [8, 8, 10, 15, 15, 20]\n  dynamics: {gravity: " +
       vec3(X_WB.linear() * standard_gravity()) + "}\n";
  return s;
}

Pose flange_down(double x, double y, double z, double yaw = 0) {
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  X.linear() = rotation_from_rpy(M_PI, 0, yaw);
  return X;
}

Plan plan_with_collision(const Cell& cell) {
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  return plan_task(cell, &checker);
}

std::vector<Eigen::VectorXd> sorted_solutions(const Plan& plan, std::size_t point) {
  std::vector<Eigen::VectorXd> qs;
  for (const Configuration& c : plan.points[point].ik.configurations) qs.push_back(c.q);
  std::sort(qs.begin(), qs.end(), [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      if (std::abs(a[i] - b[i]) > 1e-6) return a[i] < b[i];
    }
    return false;
  });
  return qs;
}

void expect_same_plan(const Plan& a, const Plan& b, double q_tol) {
  ASSERT_EQ(a.status, PlanStatus::kSuccess);
  ASSERT_EQ(b.status, PlanStatus::kSuccess);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    const auto qa = sorted_solutions(a, k), qb = sorted_solutions(b, k);
    ASSERT_EQ(qa.size(), qb.size()) << "point " << k;
    for (std::size_t j = 0; j < qa.size(); ++j) EXPECT_LT((qa[j] - qb[j]).cwiseAbs().maxCoeff(), q_tol) << "point " << k;
  }
  // The planned sequence is the same, or an equally good one (a wrist flip q4 ± π,
  // q5 → −q5, q6 ± π of the same duration: the tie is broken by rounding).
  ASSERT_EQ(a.path.sequence.size(), b.path.sequence.size());
  const int n = a.graph.dof;
  bool same = true;
  for (std::size_t k = 0; k < a.path.sequence.size(); ++k) {
    const Eigen::Map<const Eigen::VectorXd> qa(a.graph.config(static_cast<int>(k), a.path.sequence[k]), n);
    const Eigen::Map<const Eigen::VectorXd> qb(b.graph.config(static_cast<int>(k), b.path.sequence[k]), n);
    same &= (qa - qb).cwiseAbs().maxCoeff() < q_tol;
  }
  ASSERT_TRUE(a.timing && b.timing);
  EXPECT_NEAR(a.timing->duration, b.timing->duration, 1e-9 * a.timing->duration);
  if (!same) {
    EXPECT_NEAR(a.path.cost, b.path.cost, 1e-9 * a.path.cost) << "a different sequence that is not a tie";
  }
}

const std::vector<Pose> kSeam = {flange_down(0.45, -0.15, 0.25), flange_down(0.5, 0.0, 0.3, 0.4),
                                 flange_down(0.42, 0.12, 0.22, -0.3)};

TEST(BasePose, ARigidMotionOfTheWholeCellChangesNoJointValueAndNoTime) {
  Kr6Task task;
  task.points = kSeam;
  const Plan at_origin = plan_with_collision(load_text("origin.yaml", kr6_cell(task, Pose::Identity())));
  // A floor mount moved and turned, and a tilted mount (gravity turns with the cell).
  Pose moved = Pose::Identity();
  moved.translation() = Eigen::Vector3d(1.5, -0.7, 0.4);
  moved.linear() = rotation_from_rpy(0, 0, 2.1);
  Pose tilted = Pose::Identity();
  tilted.translation() = Eigen::Vector3d(-0.3, 2.0, 1.1);
  tilted.linear() = rotation_from_rpy(0.5, -0.8, 1.2);
  for (const Pose& X : {moved, tilted}) {
    const Cell cell = load_text("moved.yaml", kr6_cell(task, X));
    EXPECT_TRUE(cell.group.mounted);
    expect_same_plan(at_origin, plan_with_collision(cell), 1e-9);
  }
}

TEST(BasePose, TheNumericElmoHonoursItToo) {
  Kr6Task task;
  task.points = {kSeam[0], kSeam[1]};
  task.ik = "{solver: numeric}";
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(0.8, 0.3, -0.2);
  X.linear() = rotation_from_rpy(0.2, 0.1, -1.0);
  const Plan a = plan_with_collision(load_text("numeric0.yaml", kr6_cell(task, Pose::Identity())));
  const Plan b = plan_with_collision(load_text("numeric1.yaml", kr6_cell(task, X)));
  expect_same_plan(a, b, 1e-7);  // numeric solutions agree to the solver's tolerance
}

TEST(BasePose, TargetsAndObjectsStayInWorldCoordinatesWhenTheRobotMoves) {
  Kr6Task task;
  task.points = {flange_down(0.45, 0.25, 0.45)};  // above the block (its top at z = 0.2)
  std::string text = kr6_cell(task, Pose::Identity());
  text.insert(text.find("  ik: "), "  pose: {xyz: [0, 0, -0.3]}\n");  // the robot lower, target and block not
  const Cell lowered = load_text("lowered.yaml", text);
  const Plan p = plan_with_collision(lowered);
  ASSERT_EQ(p.status, PlanStatus::kSuccess);
  const Pose X = tool_pose(lowered.robot, lowered.group, Eigen::Map<const Eigen::VectorXd>(p.graph.config(0, p.path.sequence[0]), 6));
  EXPECT_LT((X.translation() - Eigen::Vector3d(0.45, 0.25, 0.45)).norm(), 1e-9);
  // The same target 0.3 m lower relative to the robot: a different configuration.
  const Cell origin = load_text("origin1.yaml", kr6_cell(task, Pose::Identity()));
  const Plan o = plan_with_collision(origin);
  ASSERT_EQ(o.status, PlanStatus::kSuccess);
  EXPECT_GT((Eigen::Map<const Eigen::VectorXd>(o.graph.config(0, o.path.sequence[0]), 6) -
             Eigen::Map<const Eigen::VectorXd>(p.graph.config(0, p.path.sequence[0]), 6)).norm(), 0.1);
}

const char* kTool =
    "tool:\n  name: gripper\n  flange: tool0\n  tcp: {xyz: [0.03, -0.02, 0.12], rpy: [0.2, -0.3, 0.4]}\n"
    "  mass: 1.5\n  com: [0.01, 0.0, 0.06]\n  inertia: [0.004, 0.005, 0.002, 0.0001, 0, 0]\n";

TEST(Tool, EverySolutionPutsTheTcpOnItsTargetAnalyticAndNumericAlike) {
  Kr6Task task;
  task.points = kSeam;
  task.tool = kTool;
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(0.2, -0.1, 0.05);
  X.linear() = rotation_from_rpy(0, 0, 0.7);
  const Cell opw = load_text("tool_opw.yaml", kr6_cell(task, X));
  task.ik = "{solver: numeric}";
  const Cell numeric = load_text("tool_numeric.yaml", kr6_cell(task, X));
  ASSERT_EQ(opw.robot.links[static_cast<std::size_t>(opw.group.tool_link)].name, "gripper_tcp");
  const Plan a = plan_with_collision(opw), b = plan_with_collision(numeric);
  for (const Plan* p : {&a, &b}) {
    ASSERT_EQ(p->status, PlanStatus::kSuccess);
    for (std::size_t k = 0; k < p->points.size(); ++k) {
      const Pose target = X * task.points[k];
      ASSERT_FALSE(p->points[k].ik.configurations.empty());
      for (const Configuration& c : p->points[k].ik.configurations) {
        const Pose T = tool_pose(opw.robot, opw.group, c.q);
        EXPECT_LT((T.translation() - target.translation()).norm(), 1e-9) << "point " << k;
        EXPECT_LT((T.linear() - target.linear()).norm(), 1e-9) << "point " << k;
      }
    }
  }
  expect_same_plan(a, b, 1e-7);  // the same solution sets, the same plan
}

TEST(Tool, ItsGeometryCollidesWhereTheArmDoesNot) {
  // A 12 cm finger below the flange, the TCP at its tip. A low block beside the tip
  // reaches 1 cm into the finger and stays 5 cm below the flange: only the finger touches it.
  Kr6Task task;
  task.points = {flange_down(0.45, 0.25, 0.23)};  // flange at z = 0.35
  task.obstacle = Pose(Eigen::Translation3d(0.45 + 0.012 - 0.01 + 0.05, 0.25, 0.27));
  task.obstacle_size = Eigen::Vector3d(0.1, 0.1, 0.06);  // z from 0.24 to 0.30
  const std::string tcp_only = "tool:\n  name: finger\n  flange: tool0\n  tcp: {xyz: [0, 0, 0.12]}\n";
  task.tool = tcp_only;
  EXPECT_EQ(plan_with_collision(load_text("tcp_only.yaml", kr6_cell(task, Pose::Identity()))).status, PlanStatus::kSuccess)
      << "without the finger's geometry nothing touches the block";
  task.tool = tcp_only + "  geometry:\n    - {cylinder: {radius: 0.012, length: 0.12}, pose: {xyz: [0, 0, 0.06]}}\n";
  const Plan blocked = plan_with_collision(load_text("finger.yaml", kr6_cell(task, Pose::Identity())));
  EXPECT_NE(blocked.status, PlanStatus::kSuccess);
  std::string diagnosis;
  for (const std::string& d : blocked.diagnosis) diagnosis += d + "\n";
  EXPECT_NE(diagnosis.find("finger"), std::string::npos) << diagnosis;
  EXPECT_NE(diagnosis.find("block"), std::string::npos) << diagnosis;
}

TEST(Tool, ItsMassEntersTheDynamicsAsKdlSeesItLumpedOnTheFlange) {
  Kr6Task task;
  task.points = kSeam;
  task.tool = kTool;
  Pose X = Pose::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0.5, 1.0);
  X.linear() = rotation_from_rpy(0.4, 0.3, -0.2);
  const Cell cell = load_text("tool_mass.yaml", kr6_cell(task, X));
  // The oracle: the URDF as published (base at the origin), the tool a rigid body on the
  // flange segment, gravity expressed in the base frame.
  const RobotModel bare = load_urdf(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  const PlanningGroup g = *make_planning_group(bare, "tool0");
  KDL::Chain chain = testing::to_kdl(bare, g);
  const Inertial& tool = cell.tool->inertial;
  const Eigen::Matrix3d& I = tool.I_Com_L;
  chain.addSegment(KDL::Segment("gripper", KDL::Joint(KDL::Joint::Fixed), KDL::Frame::Identity(),
                                KDL::RigidBodyInertia(tool.mass, KDL::Vector(tool.p_LCom.x(), tool.p_LCom.y(), tool.p_LCom.z()),
                                                      KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)))));
  const Eigen::Vector3d g_W = standard_gravity();  // the world's; the base is tilted
  const Eigen::Vector3d g_B = X.linear().transpose() * g_W;
  KDL::ChainIdSolver_RNE solver(chain, KDL::Vector(g_B.x(), g_B.y(), g_B.z()));
  RneaData data(cell.robot);
  Rng rng(77);
  double worst = 0, tool_effect = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd q(6), qd(6), qdd(6);
    KDL::JntArray kq(6), kqd(6), kqdd(6), tau(6);
    for (int a = 0; a < 6; ++a) {
      q[a] = rng.uniform(-2, 2);
      qd[a] = rng.uniform(-2, 2);
      qdd[a] = rng.uniform(-5, 5);
      kq(static_cast<unsigned>(a)) = q[a];
      kqd(static_cast<unsigned>(a)) = qd[a];
      kqdd(static_cast<unsigned>(a)) = qdd[a];
    }
    KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(solver.CartToJnt(kq, kqd, kqdd, f, tau), 0);
    ASSERT_EQ(cell.robot.dof, 6);  // base and tool add no joint: model q = group q
    const Eigen::VectorXd ours = inverse_dynamics_rnea(cell.robot, q, qd, qdd, g_W, data);
    const Eigen::VectorXd lag = inverse_dynamics_lagrange(cell.robot, q, qd, qdd, g_W);
    RneaData bare_data(bare);
    const Eigen::VectorXd without = inverse_dynamics_rnea(bare, q, qd, qdd, g_B, bare_data);
    for (int a = 0; a < 6; ++a) {
      worst = std::max({worst, std::abs(ours[a] - tau(static_cast<unsigned>(a))), std::abs(lag[a] - tau(static_cast<unsigned>(a)))});
      tool_effect = std::max(tool_effect, std::abs(ours[a] - without[a]));
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(tool_effect, 1.0) << "a 1.5 kg tool must change some drive torque by more than 1 N·m";
}

TEST(Tool, TheCompiledKinematicsMeetTheWorldThroughBaseAndTcp) {
  // The paper's arm with its compiled closed form, placed and with a tool: the loader
  // accepts `generated` only if it matches the generic code (pose and Jacobian, 1e-12).
  std::string text = testing::paper_cell_text();
  const std::string tool_link = "  tool_link: tip\n";
  ASSERT_NE(text.find(tool_link), std::string::npos);
  text.replace(text.find(tool_link), tool_link.size(),
               "  pose: {xyz: [0.1, 0.2, 0.3], rpy: [0, 0, 0.5]}\n");
  text.insert(text.find("objects:") == std::string::npos ? text.find("task:") : text.find("objects:"),
              "tool:\n  flange: tip\n  tcp: {xyz: [0.0, 0.0, 0.02]}\n");
  if (text.find("kinematics:") == std::string::npos) text.insert(text.find("planner:") + 9, "  kinematics: generated\n");
  const Cell cell = load_text("paper_generated.yaml", text);
  ASSERT_NE(cell.group.generated, nullptr);
  EXPECT_TRUE(cell.group.mounted);
}

TEST(CellModel, RollPitchYawRoundTrips) {
  Rng rng(5);
  for (int t = 0; t < 1000; ++t) {
    const Eigen::Matrix3d R = rotation_from_rpy(rng.uniform(-M_PI, M_PI), rng.uniform(-M_PI / 2, M_PI / 2), rng.uniform(-M_PI, M_PI));
    const Eigen::Vector3d e = rpy_from_rotation(R);
    EXPECT_LT((rotation_from_rpy(e.x(), e.y(), e.z()) - R).norm(), 1e-12);
  }
  const Eigen::Matrix3d gimbal = rotation_from_rpy(0.3, M_PI / 2, 0.5);
  const Eigen::Vector3d e = rpy_from_rotation(gimbal);
  EXPECT_LT((rotation_from_rpy(e.x(), e.y(), e.z()) - gimbal).norm(), 1e-9);
}

TEST(Diagnosis, AnOrientationOutOfReachIsGivenInDegrees) {
  // The KR 6 stretched upwards reaches z ≈ 1.16 m only with its flange up; the flange
  // pointing down there would need the wrist centre 8 cm higher than it can go.
  Kr6Task task;
  task.points = {flange_down(0.025, 0.0, 1.14)};
  const Plan p = plan_with_collision(load_text("too_high.yaml", kr6_cell(task, Pose::Identity())));
  ASSERT_EQ(p.status, PlanStatus::kUnreachable);
  ASSERT_TRUE(p.points[0].diagnosis);
  const ReachabilityDiagnosis& d = *p.points[0].diagnosis;
  EXPECT_EQ(d.reason, Unreachability::kOutsideWorkspace);
  EXPECT_GT(d.orientation_gap * 180 / M_PI, 30.0) << d.message;
  EXPECT_LT(d.orientation_gap * 180 / M_PI, 180.0) << d.message;
  EXPECT_NE(d.message.find("the position is in reach, the orientation is not"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find(" deg from the required one"), std::string::npos) << d.message;
}

void expect_input_error(const std::string& text, const std::string& field, const std::string& words);

TEST(Diagnosis, CheckListsTheGivenPosesAndWarnsOfJointMargins) {
  Kr6Task task;
  task.points = kSeam;
  std::string text = kr6_cell(task, Pose::Identity());
  const Cell plain = load_text("margin0.yaml", text);
  const Plan plan = plan_with_collision(plain);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  const CheckVerdict quiet = check_verdict(plain, plan);
  double smallest = HUGE_VAL;
  for (const JointMargin& m : quiet.joints) smallest = std::min({smallest, m.to_lower, m.to_upper});
  // A margin just above the smallest one warns for that joint; one just below does not.
  for (double factor : {0.99, 1.01}) {
    std::string t = text;
    t.insert(t.find("planner:\n") + 9, "  joint_margin: " + fmt(smallest * factor * 180 / M_PI) + "\n");
    const Cell cell = load_text("margin.yaml", t);
    const CheckVerdict v = check_verdict(cell, plan);
    EXPECT_TRUE(v.deployable);
    EXPECT_EQ(v.warnings.size(), factor > 1 ? 1u : 0u) << check_table(cell, plan, v);
    if (factor > 1 && !v.warnings.empty()) {
      EXPECT_NE(v.warnings[0].find(" deg of its "), std::string::npos) << v.warnings[0];
    }
  }
  const std::string table = check_table(plain, plan, quiet);
  EXPECT_NE(table.find("given pose"), std::string::npos) << table;
  for (const std::string label : {"P1 ", "P2 ", "P3 "}) EXPECT_NE(table.find("\n" + label), std::string::npos) << table;
  EXPECT_NE(table.find(" deg"), std::string::npos) << table;
  EXPECT_NE(table.find("minimum clearance "), std::string::npos) << table;
  EXPECT_NE(table.find(" mm between "), std::string::npos) << table;
  expect_input_error(text.insert(text.find("planner:\n") + 9, "  joint_margin: -1\n"), "planner.joint_margin", "");
}

/// A ROS-Industrial style support package of the KR 6 built in a temporary workspace:
/// meshes by package:// URI, effort="0", and (optionally) no inertials.
struct RosPackage {
  std::string root, urdf;
};
RosPackage make_ros_package(const std::string& where, bool inertials, bool efforts) {
  namespace fs = std::filesystem;
  const fs::path pkg = fs::path(where) / "kr6_support";
  fs::create_directories(pkg / "urdf");
  fs::create_directories(pkg / "meshes");
  for (const auto& e : fs::directory_iterator(testing::source_path("meshes/kuka_kr6_r700_sixx"))) {
    fs::copy_file(e.path(), pkg / "meshes" / e.path().filename(), fs::copy_options::overwrite_existing);
  }
  std::ofstream(pkg / "package.xml") << "<?xml version=\"1.0\"?>\n<package format=\"2\">\n  <name>kr6_support</name>\n"
                                        "  <version>0.1.0</version>\n</package>\n";
  std::string urdf = testing::read_file(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  urdf = std::regex_replace(urdf, std::regex("\\.\\./\\.\\./meshes/kuka_kr6_r700_sixx/"), "package://kr6_support/meshes/");
  if (!inertials) urdf = std::regex_replace(urdf, std::regex("<inertial>[\\s\\S]*?</inertial>"), "");
  if (!efforts) urdf = std::regex_replace(urdf, std::regex("effort=\"[^\"]*\""), "effort=\"0\"");
  const std::string path = (pkg / "urdf" / "kr6.urdf").string();
  std::ofstream(path) << urdf;
  return {pkg.string(), path};
}

std::string package_cell(const std::string& urdf, const std::string& extra = "") {
  return "cellplan: 1\nrobot:\n  urdf: " + urdf + "\n  tool_link: tool0\n  ik: {solver: opw}\n" + extra +
         "task:\n  coordinates: cartesian\n  orientation: rpy\n  points:\n"
         "    - {x: 0.45, y: -0.15, z: 0.25, rpy: [3.141592653589793, 0, 0]}\n"
         "    - {x: 0.5, y: 0.1, z: 0.3, rpy: [3.141592653589793, 0, 0.4]}\n"
         "planner:\n  acceleration_limits: [8, 8, 10, 15, 15, 20]\n";
}

TEST(RosPackages, APublishedPackageLoadsAndClaimsNoTorqueItDoesNotKnow) {
  const std::string ws = testing::make_temp_dir();
  const RosPackage pkg = make_ros_package(ws + "/src", false, false);
  // Found through the URDF's ancestors (it sits inside its package).
  const Cell cell = load_text("ros.yaml", package_cell(pkg.urdf));
  EXPECT_FALSE(cell.robot.dynamics_known);
  ASSERT_GE(cell.robot.warnings.size(), 2u);
  EXPECT_NE(cell.robot.warnings.front().find("effort=\"0\""), std::string::npos);
  EXPECT_NE(cell.robot.warnings.back().find("no <inertial>"), std::string::npos);
  EXPECT_FALSE(cell.planner.dynamics.drive_moment_limits.has_value()) << "unknown torques: no torque limits";
  bool meshes = false;
  for (const Link& l : cell.robot.links) {
    for (const Geometry& g : l.collision) meshes |= g.shape == Geometry::Shape::kMesh && g.mesh_path.find(pkg.root) == 0;
  }
  EXPECT_TRUE(meshes) << "the package's meshes are the links' geometry";
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  Json json = testing::parse_json(dump_json(plan_to_json(cell, plan)), "plan.json");
  EXPECT_EQ(json["torques_known"], false);
  EXPECT_TRUE(json["peak_torque"].is_null());
  EXPECT_TRUE(json["torque_ratio"].is_null());
  bool warned = false;
  for (const Json& w : json["warnings"]) warned |= w.get<std::string>().find("no <inertial>") != std::string::npos;
  EXPECT_TRUE(warned) << "the warning is in plan.json";
  const std::string csv = trajectory_csv(cell, plan);
  const std::string row = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  EXPECT_NE(row.find(",,,,,,,,,,,"), std::string::npos) << "tau and power fields stay empty: " << row;
  const std::string table = check_table(cell, plan, check_verdict(cell, plan));
  EXPECT_NE(table.find("unknown"), std::string::npos) << table;
  // Torque limits cannot be asked for without masses.
  expect_input_error(package_cell(pkg.urdf, "") + "  torque_limits: [1, 1, 1, 1, 1, 1]\n", "planner.torque_limits", "inertial");
}

// Verdicts a production engineer can sign (issue 30): what could not be checked is said in
// the verdict, every warning is in every output, ratios are against the limits in force.
TEST(Verdicts, TorquesNotVerifiedAreSaidInTheVerdictAndEveryWarningIsInEveryOutput) {
  const std::string ws = testing::make_temp_dir();
  const RosPackage pkg = make_ros_package(ws + "/src", false, false);
  const Cell cell = load_text("ros.yaml", package_cell(pkg.urdf));
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  const CheckVerdict v = check_verdict(cell, plan);
  ASSERT_TRUE(v.deployable) << check_table(cell, plan, v);
  ASSERT_EQ(v.torques_not_verified.size(), 2u);
  EXPECT_EQ(verdict_text(v), "DEPLOYABLE (torques not verified: the URDF gives no <inertial> for a moving link; the effort of "
                             "joint_a1, joint_a2, joint_a3, joint_a4, joint_a5, joint_a6 is unknown (effort=\"0\" in the URDF))");
  const std::string table = check_table(cell, plan, v);
  EXPECT_NE(table.find("verdict: " + verdict_text(v)), std::string::npos) << table;
  // The loader's warnings reach check's text and JSON, plan.json and the plan's summary.
  const Json check = testing::parse_json(dump_json(check_to_json(cell, plan, v)), "check --json");
  const Json planned = testing::parse_json(dump_json(plan_to_json(cell, plan)), "plan.json");
  for (const std::string& w : cell.robot.warnings) {
    EXPECT_NE(table.find("WARNING: " + w), std::string::npos) << w;
    EXPECT_NE(std::find(check["warnings"].begin(), check["warnings"].end(), Json(w)), check["warnings"].end()) << w;
    EXPECT_NE(std::find(planned["warnings"].begin(), planned["warnings"].end(), Json(w)), planned["warnings"].end()) << w;
  }
  EXPECT_EQ(check["verdict"], verdict_text(v));
  EXPECT_EQ(check["torques_not_verified"].size(), 2u);
  // Efforts that are all one round number are placeholders: said, not trusted.
  std::string urdf = testing::read_file(pkg.urdf);
  const RosPackage known = make_ros_package(ws + "/known", true, true);
  urdf = std::regex_replace(testing::read_file(known.urdf), std::regex("effort=\"[^\"]*\""), "effort=\"100\"");
  std::ofstream(known.urdf) << urdf;
  const Cell placeholder = load_text("placeholder.yaml", package_cell(known.urdf));
  const Plan p2 = plan_with_collision(placeholder);
  const CheckVerdict v2 = check_verdict(placeholder, p2);
  ASSERT_EQ(v2.torques_not_verified.size(), 1u) << check_table(placeholder, p2, v2);
  EXPECT_NE(v2.torques_not_verified[0].find("every joint's effort is 100 N·m in the URDF, a placeholder"), std::string::npos);
  EXPECT_NE(std::find_if(v2.warnings.begin(), v2.warnings.end(), [](const std::string& w) { return w.find("placeholder") != std::string::npos; }),
            v2.warnings.end());
  std::filesystem::remove_all(ws);
}

TEST(Verdicts, TheTorqueRatioIsAgainstTheLimitsInForce) {
  const std::string ws = testing::make_temp_dir();
  const RosPackage pkg = make_ros_package(ws + "/src", true, true);
  const Cell cell = load_text("limits.yaml", package_cell(pkg.urdf, "") + "  torque_limits: [400, 400, 200, 60, 60, 30]\n");
  ASSERT_EQ(cell.planner.dynamics.limit_source, TorqueLimitSource::kCell);
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  const Json json = testing::parse_json(dump_json(plan_to_json(cell, plan)), "plan.json");
  const CheckVerdict v = check_verdict(cell, plan);
  // Each limit says where it comes from.
  EXPECT_EQ(json["limit_sources"]["position"], "urdf");
  EXPECT_EQ(json["limit_sources"]["velocity"], "urdf");
  EXPECT_EQ(json["limit_sources"]["acceleration"], "cell");
  EXPECT_TRUE(json["limit_sources"]["jerk"].is_null());
  EXPECT_EQ(json["limit_sources"]["torque"], "cell");
  const double limits[] = {400, 400, 200, 60, 60, 30};
  for (int a = 0; a < 6; ++a) {
    const double expect = plan.dynamics.peak_drive_moment[a] / limits[a];
    EXPECT_DOUBLE_EQ(json["torque_ratio"][static_cast<std::size_t>(a)].get<double>(), expect) << a;
    EXPECT_DOUBLE_EQ(v.joints[static_cast<std::size_t>(a)].torque_ratio, expect) << a;
    EXPECT_NE(expect, plan.dynamics.peak_torque[a] / cell.group.limits.effort()[a]) << "not the URDF's effort";
  }
  std::filesystem::remove_all(ws);
}

TEST(Verdicts, EstimatedLimitsAreSaidWhereverTheLimitsAre) {
  const std::string ws = testing::make_temp_dir();
  const RosPackage pkg = make_ros_package(ws + "/src", true, true);
  const Cell cell = load_text("estimates.yaml", package_cell(pkg.urdf, "  limit_sources: {torque: estimate, acceleration: "
                                                                       "estimate, velocity: data sheet}\n"));
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  const Json json = testing::parse_json(dump_json(plan_to_json(cell, plan)), "plan.json");
  EXPECT_EQ(json["limit_sources"]["torque"], "estimate");
  EXPECT_EQ(json["limit_sources"]["acceleration"], "estimate");
  EXPECT_EQ(json["limit_sources"]["velocity"], "data sheet");
  EXPECT_EQ(json["limit_sources"]["position"], "urdf");  // not declared: where it comes from
  EXPECT_TRUE(json["limit_sources"]["jerk"].is_null());  // no such limit, whatever is declared
  const CheckVerdict v = check_verdict(cell, plan);
  ASSERT_TRUE(v.deployable) << check_table(cell, plan, v);
  EXPECT_EQ(verdict_text(v), "DEPLOYABLE (torques not verified: the torque limits are estimates (robot.limit_sources.torque), "
                             "not the drives' data)");
  const std::string warning = "the acceleration limits are estimates (robot.limit_sources.acceleration): the cycle time "
                              "holds as far as the robot meets them";
  EXPECT_NE(std::find(v.warnings.begin(), v.warnings.end(), warning), v.warnings.end()) << check_table(cell, plan, v);
  EXPECT_NE(std::find(json["warnings"].begin(), json["warnings"].end(), Json(warning)), json["warnings"].end());
  // Only the two words, only the five kinds.
  expect_input_error(package_cell(pkg.urdf, "  limit_sources: {torque: datasheet}\n"), "robot.limit_sources.torque",
                     "must be \"data sheet\" or \"estimate\"");
  expect_input_error(package_cell(pkg.urdf, "  limit_sources: {effort: estimate}\n"), "robot.limit_sources.effort", "unknown key");
  std::filesystem::remove_all(ws);
}

TEST(RosPackages, AnUnknownEffortTurnsOffThatLimitOnly) {
  const std::string ws = testing::make_temp_dir();
  const RosPackage pkg = make_ros_package(ws + "/src", true, false);
  const Cell cell = load_text("effort0.yaml", package_cell(pkg.urdf));
  EXPECT_TRUE(cell.robot.dynamics_known);
  ASSERT_TRUE(cell.planner.dynamics.drive_moment_limits);
  for (int a = 0; a < 6; ++a) EXPECT_FALSE(std::isfinite((*cell.planner.dynamics.drive_moment_limits)[a]));
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  Json json = testing::parse_json(dump_json(plan_to_json(cell, plan)), "plan.json");
  ASSERT_EQ(json["effort_limits"].size(), 6u);
  EXPECT_TRUE(json["effort_limits"][0].is_null()) << "an unknown limit is null, not a number";
}

TEST(RosPackages, PackagesAreFoundByTheCellsMapOrRosPackagePath) {
  namespace fs = std::filesystem;
  const std::string dir = testing::make_temp_dir();
  const RosPackage pkg = make_ros_package(dir + "/pkgs", true, true);
  // A URDF outside its package: only the map or ROS_PACKAGE_PATH can find it.
  const std::string urdf = dir + "/elsewhere/kr6.urdf";
  fs::create_directories(dir + "/elsewhere");
  fs::copy_file(pkg.urdf, urdf);
  unsetenv("ROS_PACKAGE_PATH");
  expect_input_error(package_cell(urdf), "link 'base_link' <mesh filename>", "package 'kr6_support'");
  const Cell mapped = load_text("mapped.yaml", package_cell(urdf, "  packages: {kr6_support: " + pkg.root + "}\n"));
  EXPECT_TRUE(mapped.robot.dynamics_known);
  setenv("ROS_PACKAGE_PATH", (dir + "/nothing:" + dir + "/pkgs").c_str(), 1);
  const Cell from_env = load_text("env.yaml", package_cell(urdf));
  unsetenv("ROS_PACKAGE_PATH");
  EXPECT_EQ(from_env.robot.links.size(), mapped.robot.links.size());
  expect_input_error(package_cell(urdf, "  packages: {kr6_support: " + dir + "/missing}\n"), "robot.packages.kr6_support",
                     "not found");
}

std::string kr6_pick_place(const std::string& task_extra, const std::string& planner_extra = "") {
  return "cellplan: 1\nrobot:\n  urdf: " + testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf") +
         "\n  tool_link: tool0\n  ik: {solver: opw}\ntask:\n  coordinates: cartesian\n  orientation: rpy\n"
         "  pick: {x: 0.45, y: -0.2, z: 0.25, rpy: [3.141592653589793, 0, 0]}\n"
         "  place: {x: 0.45, y: 0.2, z: 0.3, rpy: [3.141592653589793, 0, 0.5]}\n  approach: 0.05\n  retreat: 0.05\n" +
         task_extra + "planner:\n  acceleration_limits: [8, 8, 10, 15, 15, 20]\n" + planner_extra;
}

int point_index(const Plan& plan, const std::string& label) {
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    if (plan.points[k].point.label == label) return static_cast<int>(k);
  }
  return -1;
}

TEST(Gripper, TheRobotRestsAtThePickAndThePlaceAndTheCycleIsTheSum) {
  const Cell cell = load_text("gripper.yaml", kr6_pick_place("  gripper: {close_time: 0.3, open_time: 0.2}\n"));
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  const TimingResult& tm = *plan.timing;
  ASSERT_EQ(tm.events.size(), 2u);
  EXPECT_EQ(tm.events[0].label, "pick");
  EXPECT_EQ(tm.events[0].action, GripperAction::kGrasp);
  EXPECT_DOUBLE_EQ(tm.events[0].duration, 0.3);
  EXPECT_EQ(tm.events[1].label, "place");
  EXPECT_EQ(tm.events[1].action, GripperAction::kRelease);
  EXPECT_DOUBLE_EQ(tm.events[1].duration, 0.2);
  // At rest on the planned configuration through each dwell.
  const std::vector<Eigen::VectorXd> qs = sequence_configurations(plan.graph, plan.path.sequence);
  Eigen::VectorXd q, qd, qdd;
  for (const TimedEvent& e : tm.events) {
    const int k = point_index(plan, e.label);
    ASSERT_GE(k, 0);
    EXPECT_NEAR(tm.knot_of_support_point[static_cast<std::size_t>(k)], e.time, 1e-12) << "the knot is the arrival";
    for (double f : {0.0, 0.5, 1.0}) {
      tm.trajectory.evaluate(e.time + f * e.duration, q, qd, qdd);
      EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-9) << e.label << " at " << f;
      EXPECT_LT((q - qs[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff(), 1e-9) << e.label << " at " << f;
    }
  }
  // The cycle: each segment timed on its own, rest to rest, plus the dwells.
  const int pick = point_index(plan, "pick"), place = point_index(plan, "place");
  double sum = 0.5;
  const std::vector<std::pair<int, int>> segments = {{0, pick}, {pick, place}, {place, static_cast<int>(qs.size()) - 1}};
  for (const auto& [a, b] : segments) {
    const std::vector<Eigen::VectorXd> part(qs.begin() + a, qs.begin() + b + 1);
    sum += time_configurations(PlanningProblem(cell), part, TimingDetail::kFull).duration;
  }
  EXPECT_NEAR(tm.duration, sum, 1e-9 * sum);
  // Without a gripper the motion passes through pick and place: one C² path, no events.
  // (Here that is slower than stopping: approach and retreat reverse along the hand's
  // axis, and a smooth path through a reversal bulges out.)
  const Plan through = plan_with_collision(load_text("no_gripper.yaml", kr6_pick_place("")));
  ASSERT_EQ(through.status, PlanStatus::kSuccess);
  EXPECT_TRUE(through.timing->events.empty());
  EXPECT_EQ(through.timing->segments, 1);
  EXPECT_EQ(tm.segments, 3);
  const std::string csv = events_csv(cell, plan);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;
  EXPECT_EQ(csv.rfind("t,event,point,duration\n0.", 0), 0u) << csv;
  EXPECT_NE(csv.find(",close,pick,0.3"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",open,place,0.2"), std::string::npos) << csv;
}

TEST(Part, ItsMassOnTheTcpIsWhatKdlSeesWithThePartLumpedOnTheFlange) {
  const RobotModel bare = load_urdf(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  const PlanningGroup g = *make_planning_group(bare, "tool0");
  Inertial part;
  part.mass = 4.0;
  part.p_LCom = Eigen::Vector3d(0.02, -0.01, 0.08);
  part.I_Com_L << 0.01, 0.001, 0, 0.001, 0.02, 0.002, 0, 0.002, 0.015;
  const RobotModel loaded = with_payload(bare, g.tool_link, part);
  KDL::Chain chain = testing::to_kdl(bare, g);
  const Eigen::Matrix3d& I = part.I_Com_L;
  chain.addSegment(KDL::Segment("part", KDL::Joint(KDL::Joint::Fixed), KDL::Frame::Identity(),
                                KDL::RigidBodyInertia(part.mass, KDL::Vector(part.p_LCom.x(), part.p_LCom.y(), part.p_LCom.z()),
                                                      KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)))));
  const Eigen::Vector3d grav = standard_gravity();
  KDL::ChainIdSolver_RNE solver(chain, KDL::Vector(grav.x(), grav.y(), grav.z()));
  RneaData data(loaded);
  Rng rng(11);
  double worst = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd q(6), qd(6), qdd(6);
    KDL::JntArray kq(6), kqd(6), kqdd(6), tau(6);
    for (int a = 0; a < 6; ++a) {
      kq(static_cast<unsigned>(a)) = q[a] = rng.uniform(-2, 2);
      kqd(static_cast<unsigned>(a)) = qd[a] = rng.uniform(-2, 2);
      kqdd(static_cast<unsigned>(a)) = qdd[a] = rng.uniform(-5, 5);
    }
    KDL::Wrenches f(chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(solver.CartToJnt(kq, kqd, kqdd, f, tau), 0);
    const Eigen::VectorXd ours = inverse_dynamics_rnea(loaded, q, qd, qdd, grav, data);
    const Eigen::VectorXd lag = inverse_dynamics_lagrange(loaded, q, qd, qdd, grav);
    for (int a = 0; a < 6; ++a) {
      worst = std::max({worst, std::abs(ours[a] - tau(static_cast<unsigned>(a))), std::abs(lag[a] - tau(static_cast<unsigned>(a)))});
    }
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(Part, AHeavierPartTakesAsLongOrLongerAndNeverBreaksATorqueLimit) {
  const std::string limits = "  torque_limits: [100, 110, 40, 20, 20, 10]\n";
  double previous = 0, first = 0;
  for (double mass : {0.0, 3.0, 6.0}) {
    const Cell cell = load_text("part.yaml", kr6_pick_place("  gripper: {close_time: 0.3, open_time: 0.2}\n  part: {mass: " +
                                                                fmt(mass) + ", com: [0, 0, 0.05]}\n",
                                                            limits));
    const Plan plan = plan_with_collision(cell);
    ASSERT_EQ(plan.status, PlanStatus::kSuccess) << mass << " kg";  // the delivery invariant: every limit met
    const TimingResult& tm = *plan.timing;
    ASSERT_EQ(tm.carrying.size(), 1u);
    EXPECT_NEAR(tm.carrying[0].first, tm.events[0].time + 0.3, 1e-12) << "carried once the gripper has closed";
    EXPECT_NEAR(tm.carrying[0].second, tm.events[1].time + 0.2, 1e-12) << "until it has opened";
    EXPECT_GE(tm.duration, previous - 1e-9) << mass << " kg";
    if (mass == 0) first = tm.duration;
    previous = tm.duration;
    // The torques reported while carrying are the loaded arm's.
    const RobotModel loaded = with_payload(cell.robot, cell.group.tool_link, *cell.part);
    RneaData data(loaded);
    int checked = 0;
    for (std::size_t i = 0; i < plan.samples.t.size(); ++i) {
      const double t = plan.samples.t[i];
      if (!(t > tm.carrying[0].first && t < tm.carrying[0].second)) continue;
      const Eigen::VectorXd tau = inverse_dynamics_rnea(loaded, plan.samples.q[i], plan.samples.qd[i], plan.samples.qdd[i],
                                                        cell.planner.dynamics.gravity, data);
      EXPECT_LT((tau - plan.samples.torque[i]).cwiseAbs().maxCoeff(), 1e-9);
      ++checked;
    }
    EXPECT_GT(checked, 5);
  }
  EXPECT_GT(previous, first * 1.01) << "with 6 kg the torque limit of A2 sets the pace";
  // A drive too weak to hold the part is named, not slowed into a violation.
  const Plan weak = plan_with_collision(load_text(
      "weak.yaml", kr6_pick_place("  gripper: {close_time: 0.3}\n  part: {mass: 6}\n", "  torque_limits: [100, 80, 40, 20, 20, 10]\n")));
  EXPECT_NE(weak.status, PlanStatus::kSuccess);
  std::string why;
  for (const std::string& d : weak.diagnosis) why += d;
  EXPECT_NE(why.find("joint 2"), std::string::npos) << why;
}

TEST(Part, AToolAndPartHeavierThanTheRatedPayloadAreNotDeployable) {
  auto cell_with = [](const std::string& rated, double part) {
    std::string text = kr6_pick_place("  gripper: {close_time: 0.3}\n  part: {mass: " + fmt(part) + "}\n");
    return text.insert(text.find("  ik: "), "  rated_payload: " + rated + "\n");
  };
  const Cell light = load_text("light.yaml", cell_with("6", 5.5));
  ASSERT_TRUE(light.rated_payload.has_value());
  EXPECT_EQ(*light.rated_payload, 6.0);
  const Plan plan = plan_with_collision(light);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  EXPECT_TRUE(check_verdict(light, plan).deployable);
  const Cell heavy = load_text("heavy.yaml", cell_with("6", 6.5));
  const Plan heavy_plan = plan_with_collision(heavy);
  const CheckVerdict v = check_verdict(heavy, heavy_plan);
  EXPECT_FALSE(v.deployable);
  bool named = false;
  for (const std::string& r : v.reasons) named |= r.find("rated payload of 6.00 kg") != std::string::npos && r.find("6.50 kg") != std::string::npos;
  EXPECT_TRUE(named) << (v.reasons.empty() ? "" : v.reasons.front());
  expect_input_error(cell_with("-1", 1), "robot.rated_payload", "");
  expect_input_error(cell_with("heavy", 1), "robot.rated_payload", "");
}

TEST(Gripper, BadValuesNameTheField) {
  expect_input_error(kr6_pick_place("  gripper: {close_time: -1}\n"), "task.gripper.close_time", "");
  expect_input_error(kr6_pick_place("  gripper: {close: 1}\n"), "task.gripper.close", "unknown");
  expect_input_error(kr6_pick_place("  part: {com: [0, 0, 0]}\n"), "task.part.mass", "missing");
  expect_input_error(kr6_pick_place("  part: {mass: 1, inertia: [1, 1, 3, 0, 0, 0]}\n"), "task.part.inertia", "not the inertia");
  Kr6Task task;
  task.points = {kSeam[0]};
  std::string points = kr6_cell(task, Pose::Identity());
  points.insert(points.find("  points:"), "  gripper: {close_time: 1}\n");
  expect_input_error(points, "task.gripper", "only with pick and place");
}

void expect_input_error(const std::string& text, const std::string& field, const std::string& words) {
  const std::string path = write_cell("bad.yaml", text);
  try {
    (void)load_cell(path);
    ADD_FAILURE() << "accepted: " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(CellModel, EveryNewKeyRefusesABadValueNamingTheField) {
  Kr6Task task;
  task.points = {kSeam[0]};
  const std::string base = kr6_cell(task, Pose::Identity());
  auto with_tool = [&](const std::string& tool) {
    std::string t = base;
    t.replace(t.find("  tool_link: tool0\n"), 19, "");
    return t.insert(t.find("objects:"), tool);
  };
  auto with_pose = [&](const std::string& pose) {
    std::string t = base;
    return t.insert(t.find("  ik: "), "  pose: " + pose + "\n");
  };
  expect_input_error(with_pose("{xyz: [0, .nan, 0]}"), "robot.pose.xyz[1]", "");
  expect_input_error(with_pose("{xyz: [0, 0, 0], rpy: [0, 0]}"), "robot.pose.rpy", "3");
  expect_input_error(with_pose("{xyz: [0, 0, 0], turn: 1}"), "robot.pose.turn", "unknown");
  expect_input_error(with_tool("tool:\n  flange: nowhere\n"), "tool.flange", "not in the URDF");
  expect_input_error(with_tool("tool:\n  tcp: {xyz: [0, 0, 0.1]}\n"), "tool.flange", "missing");
  expect_input_error(with_tool("tool:\n  flange: tool0\n  mass: -1\n"), "tool.mass", "");
  expect_input_error(with_tool("tool:\n  flange: tool0\n  mass: 1\n  inertia: [1, 1, 3, 0, 0, 0]\n"), "tool.inertia",
                     "not the inertia of a body");
  expect_input_error(with_tool("tool:\n  flange: tool0\n  inertia: [1, 1, 1, 0, 0, 0]\n"), "tool.inertia", "mass");
  expect_input_error(with_tool("tool:\n  flange: tool0\n  name: link_1\n"), "tool.name", "already has a link");
  expect_input_error(with_tool("tool:\n  flange: tool0\n  geometry:\n    - {pose: {xyz: [0, 0, 0]}}\n"), "tool.geometry[0]",
                     "exactly one of");
  expect_input_error(with_tool("tool:\n  flange: tool0\n  grip: 1\n"), "tool.grip", "unknown");
  std::string both = base;
  both.insert(both.find("objects:"), "tool:\n  flange: tool0\n");
  expect_input_error(both, "robot.tool_link", "not both");
}

}  // namespace
}  // namespace cellplan
