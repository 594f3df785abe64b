// The Universal Robots closed form: FK(IK(x)) = x for every branch, the configuration the
// pose came from among them, the parameters equal to the URDF's forward kinematics, ELMO
// through it on the UR5e cell, and the cell file's checks of its parameters.
#include <cmath>
#include <fstream>
#include <random>
#include <regex>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/elmo.h"
#include "cellplan/error.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/ik_all_solutions.h"
#include "cellplan/ur_kinematics.h"
#include "test_support.h"

namespace cellplan {
namespace {

const UrParameters kUr5e{0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996};

double angle_gap(const std::array<double, 6>& a, const double* b) {
  double d = 0;
  for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(std::remainder(a[static_cast<std::size_t>(i)] - b[i], 2 * M_PI)));
  return d;
}

TEST(UrKinematics, EveryBranchReachesThePoseAndOneIsTheConfigurationItCameFrom) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  int branches = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    double q[6];
    for (double& x : q) x = u(rng);
    const Pose X = ur_forward(kUr5e, q);
    const std::array<UrSolution, 8> sols = ur_inverse(kUr5e, X);
    bool found = false;
    for (const UrSolution& s : sols) {
      if (!s.valid) continue;
      ++branches;
      EXPECT_LT((ur_forward(kUr5e, s.q.data()).matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-9) << trial;
      found |= angle_gap(s.q, q) < 1e-7;
    }
    EXPECT_TRUE(found) << "trial " << trial;
  }
  EXPECT_GT(branches, 10000 * 6) << "most poses of a random configuration have (nearly) all eight branches";
}

TEST(UrKinematics, AnUnreachablePoseHasNoBranchAndTheWristSingularityIsFlagged) {
  Pose far = Pose::Identity();
  far.translation() = Eigen::Vector3d(1.5, 0, 0.2);
  for (const UrSolution& s : ur_inverse(kUr5e, far)) EXPECT_FALSE(s.valid);
  const double q[6] = {0.3, -1.2, 1.1, -0.4, 0.0, 0.7};  // θ5 = 0: axes 4 and 6 align
  const Pose X = ur_forward(kUr5e, q);
  int singular = 0;
  for (const UrSolution& s : ur_inverse(kUr5e, X)) {
    if (!s.valid) continue;
    singular += s.wrist_singular;
    EXPECT_LT((ur_forward(kUr5e, s.q.data()).matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-7);
  }
  EXPECT_GT(singular, 0);
}

std::string ur5e_cell() {
  std::string t = testing::read_file(testing::source_path("cells/ur5e_pick_place.yaml"));
  t = std::regex_replace(t, std::regex("urdf: robots/"), "urdf: " + testing::source_path("cells/robots/"));
  return std::regex_replace(t, std::regex("mesh: \\.\\./meshes/"), "mesh: " + testing::source_path("meshes/"));
}

std::string write(const std::string& name, const std::string& text) {
  static const std::string dir = testing::make_temp_dir();
  std::ofstream(dir + "/" + name) << text;
  return dir + "/" + name;
}

TEST(UrKinematics, TheUr5eUrdfIsTheDenavitHartenbergChainAndElmoFindsEveryConfiguration) {
  const Cell cell = load_cell(write("ur5e.yaml", ur5e_cell()));
  ASSERT_EQ(cell.ik_solver->name(), "ur");
  ASSERT_TRUE(cell.group.mounted) << "the tool's TCP is the guided frame";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  // The flange of the URDF model (tool removed: X_FT⁻¹) against ur_forward.
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(6);
    for (int a = 0; a < 6; ++a) q[a] = u(rng);
    const Pose tcp = tool_pose(cell.robot, cell.group, q);
    const Pose flange = tcp * cell.group.X_FT.inverse(Eigen::Isometry);
    EXPECT_LT((flange.matrix() - ur_forward(kUr5e, q.data()).matrix()).cwiseAbs().maxCoeff(), 1e-12);
  }
  const std::vector<SupportPointResult> points = elmo(PlanningProblem(cell));
  ASSERT_FALSE(points.empty());
  for (const SupportPointResult& p : points) {
    ASSERT_FALSE(p.ik.configurations.empty()) << p.point.label;
    for (const Configuration& c : p.ik.configurations) {
      EXPECT_TRUE(cell.group.limits.contains(c.q, 1e-12)) << p.point.label;
      EXPECT_LT(goal_function(cell.robot, cell.group, p.point.target, c.q), 1e-16) << p.point.label;
    }
  }
  // Shoulder lift kept in [−π, 0] by robot.joint_limits: 4 of the 8 branches at the pick.
  EXPECT_EQ(points[0].ik.configurations.size(), 4u);
}

// The closed form and the numeric ELMO (multi-start search, no UR knowledge) find the same
// configuration sets on poses of random configurations, joint ranges one turn.
TEST(UrKinematics, TheSameSolutionSetsAsTheNumericElmo) {
  std::string text = ur5e_cell();
  const auto lo = text.find("  joint_limits:");
  const auto hi = text.find("  controller:");
  text.erase(lo, hi - lo);
  Cell analytic = load_cell(write("ur5e_full.yaml", text));
  // One turn per joint, so that the sets are finite and comparable.
  const Eigen::VectorXd turn = Eigen::VectorXd::Constant(6, M_PI);
  analytic.group.limits = JointLimits(analytic.group.limits.names(), -turn, turn, analytic.group.limits.velocity(),
                                      analytic.group.limits.effort());
  Cell numeric = analytic;
  numeric.ik_solver = numeric_ik_solver();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2.8, 2.8);
  IkOptions options = analytic.planner.ik;
  options.regions_per_joint = 3;
  options.max_regions = 729;
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Eigen::VectorXd q(6);
    for (int a = 0; a < 6; ++a) q[a] = u(rng);
    const Pose X = tool_pose(analytic.robot, analytic.group, q);
    PoseTarget target;
    target.p_WT = X.translation();
    target.R_WT = X.linear();
    Rng ra(1), rb(1);
    const IkResult a = analytic.ik_solver->solve(analytic.robot, analytic.group, target, options, {}, ra);
    const IkResult b = numeric.ik_solver->solve(numeric.robot, numeric.group, target, options, {}, rb);
    ASSERT_FALSE(a.configurations.empty());
    ASSERT_EQ(a.configurations.size(), b.configurations.size()) << "trial " << trial;
    for (std::size_t j = 0; j < a.configurations.size(); ++j) {
      EXPECT_LT((a.configurations[j].q - b.configurations[j].q).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << " j " << j;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 12);
}

void expect_input_error(const std::string& text, const std::string& field, const std::string& words) {
  try {
    (void)load_cell(write("bad.yaml", text));
    ADD_FAILURE() << "accepted: " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

std::string edited(const std::string& from, const std::string& to) {
  std::string t = ur5e_cell();
  const auto pos = t.find(from);
  if (pos == std::string::npos) throw std::runtime_error("no '" + from + "'");
  return t.replace(pos, from.size(), to);
}

TEST(UrKinematics, TheCellFileChecksTheParametersTheLimitsAndTheController) {
  expect_input_error(edited("d4: 0.1333", "d4: 0.14"), "robot.ik", "do not match the URDF");
  expect_input_error(edited("d4: 0.1333, ", ""), "robot.ik.d4", "missing");
  expect_input_error(edited("d6: 0.0996}", "d6: 0.0996, c4: 1}"), "robot.ik.c4", "unknown key");
  expect_input_error(edited("upper: [3.141592653589793, 0,", "upper: [3.141592653589793, -3.2,"), "robot.joint_limits",
                     "is not below upper");
  expect_input_error(edited("lower: [-3.141592653589793,", "lower: [-7,"), "robot.joint_limits.lower[0]", "below the URDF's limit");
  expect_input_error(edited("vendor: ur", "vendor: fanuc"), "robot.controller.vendor", "expected ur, abb or kuka");
  expect_input_error(edited("model: e-series", "model: cb2"), "robot.controller.model", "e-series or cb3");
  expect_input_error(edited("gripper_output: 0}", "gripper_output: 9}"), "robot.controller.gripper_output", "0..7");
  expect_input_error(edited("gripper_output: 0}", "gripper_output: 0, j23_coupled: true}"), "robot.controller.j23_coupled",
                     "only ABB");
  expect_input_error(edited("gripper_output: 0}", "gripper_output: 0, signs: [1, 1, 2, 1, 1, 1]}"),
                     "robot.controller.signs[2]", "1 or -1");
}

}  // namespace
}  // namespace cellplan
