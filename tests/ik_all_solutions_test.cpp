// ELMO: every configuration, checked by FK(IK(x)) = x and against the closed form.
#include "cellplan/elmo.h"
#include "cellplan/ik_all_solutions.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cellplan/forward_kinematics.h"
#include "cellplan/urdf_loader.h"
#include "test_support.h"

namespace cellplan {
namespace {

using testing::kL1;
using testing::kL2;
using testing::kL3;
using testing::kL4;

using testing::read_file;

double pose_error(const RobotModel& model, const PlanningGroup& group, const PoseTarget& t,
                  const Eigen::VectorXd& q) {
  const Pose X = tool_pose(model, group, q);
  double e = (X.translation() - t.p_WT).cwiseAbs().maxCoeff();
  if (t.R_WT) e = std::max(e, (X.linear() - *t.R_WT).cwiseAbs().maxCoeff());
  return e;
}

TEST(Elmo, EveryConfigurationOfThePaperCellReachesItsTarget) {
  const Cell& cell = testing::paper_cell();
  const auto points = elmo(PlanningProblem(cell));
  ASSERT_EQ(points.size(), 11u);
  for (const auto& p : points) {
    ASSERT_EQ(p.ik.configurations.size(), 2u) << p.point.label;
    for (const Configuration& c : p.ik.configurations) {
      EXPECT_LT(pose_error(cell.robot, cell.group, p.point.target, c.q), 1e-9) << p.point.label;
      EXPECT_TRUE(cell.group.limits.contains(c.q)) << p.point.label;
      EXPECT_FALSE(c.singular);
    }
  }
}

/// Target of the paper arm's tip for joint vector q, in the hand_angle form.
struct HandTarget {
  double r, zeta, theta, chi;
};
HandTarget hand_target(const Eigen::VectorXd& q) {
  const double phi = q[1] + q[2] + q[3];
  return {kL2 * std::cos(q[1]) - kL3 * std::cos(q[1] + q[2]) + kL4 * std::cos(phi),
          kL1 + kL2 * std::sin(q[1]) - kL3 * std::sin(q[1] + q[2]) + kL4 * std::sin(phi), q[0],
          phi - 1.5 * M_PI};
}

bool near_boundary(const JointLimits& limits, const Eigen::Vector4d& q, double tol) {
  for (int a = 0; a < 4; ++a) {
    if (std::abs(q[a] - limits.lower()[a]) < tol || std::abs(q[a] - limits.upper()[a]) < tol) return true;
  }
  return false;
}

// 1000 seeded random reachable targets: ELMO returns exactly the closed-form set.
// Targets are skipped (and counted) where the set is ill-posed for a comparison:
// a closed-form solution within 1e-6 of a joint bound (it may fall either side of
// the bound in floating point) or within 1e-3 of the elbow singularity sin q3 = 0
// (the two branches merge there).
TEST(Elmo, MatchesClosedFormOnRandomTargets) {
  const Cell& cell = testing::paper_cell();
  const int count = std::getenv("CELLPLAN_SOAK") ? 20000 : 1000;
  Rng rng(2024);
  int compared = 0, skipped = 0, total_solutions = 0;
  for (int trial = 0; trial < count; ++trial) {
    Eigen::VectorXd q(4);
    for (int a = 0; a < 4; ++a) q[a] = rng.uniform(cell.group.limits.lower()[a], cell.group.limits.upper()[a]);
    const HandTarget h = hand_target(q);
    const auto expected = testing::paper_arm_closed_form(h.r, h.zeta, h.theta, h.chi);
    bool skip = false;
    for (const auto& e : expected) {
      skip |= near_boundary(cell.group.limits, e, 1e-6) || std::abs(std::sin(e[2])) < 1e-3;
    }
    if (skip) {
      ++skipped;
      continue;
    }
    ++compared;
    TaskPoint tp;
    tp.c = Eigen::Vector3d(h.r, h.zeta, h.theta);
    tp.o = Eigen::VectorXd::Constant(1, h.chi);
    const PoseTarget target = make_target(TaskCoordinates::kCylindrical, TaskOrientation::kHandAngle, tp);
    Rng ik_rng(derive_seed(99, static_cast<std::uint64_t>(trial)));
    const IkResult r = ik_all_solutions(cell.robot, cell.group, target, cell.planner.ik, {}, ik_rng);
    ASSERT_EQ(r.configurations.size(), expected.size())
        << "trial " << trial << " q = " << q.transpose();
    for (const auto& e : expected) {
      bool found = false;
      for (const auto& c : r.configurations) found |= (c.q - Eigen::VectorXd(e)).cwiseAbs().maxCoeff() < 1e-8;
      EXPECT_TRUE(found) << "trial " << trial << ": closed-form solution " << e.transpose() << " missed";
    }
    for (const auto& c : r.configurations) {
      EXPECT_LT(pose_error(cell.robot, cell.group, target, c.q), 1e-9);
    }
    total_solutions += static_cast<int>(expected.size());
  }
  EXPECT_GT(compared, count * 95 / 100) << "skipped " << skipped;
  EXPECT_GT(total_solutions, compared);  // most targets have both branches
}

TEST(Elmo, ContinuationFindsTheSameSetAsAFreshSearch) {
  const Cell& cell = testing::paper_cell();
  Cell no_continuation = cell;
  no_continuation.planner.continuation = false;
  const auto a = elmo(PlanningProblem(cell)), b = elmo(PlanningProblem(no_continuation));
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].ik.configurations.size(), b[k].ik.configurations.size());
    for (std::size_t j = 0; j < a[k].ik.configurations.size(); ++j) {
      EXPECT_LT((a[k].ik.configurations[j].q - b[k].ik.configurations[j].q).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}


// A column range of 4π: every solution appears twice, q1 and q1 + 2π or q1 - 2π.
TEST(Elmo, RangeOverTwoPiListsEveryCopy) {
  std::string urdf = read_file(testing::source_path("cells/robots/paper_arm.urdf"));
  const std::string from = R"(<limit lower="0" upper="6.283185307179586" velocity="2.0" effort="60"/>)";
  const auto pos = urdf.find(from);
  ASSERT_NE(pos, std::string::npos);
  urdf.replace(pos, from.size(), R"(<limit lower="-6.283185307179586" upper="6.283185307179586" velocity="2.0" effort="60"/>)");
  const RobotModel model = parse_urdf(urdf, testing::source_path("cells/robots/x.urdf"));
  const PlanningGroup group = *make_planning_group(model, "tip");
  const Cell& cell = testing::paper_cell();
  Rng rng(1);
  const IkResult r = ik_all_solutions(model, group, cell.support_points[5].target, cell.planner.ik, {}, rng);
  ASSERT_EQ(r.configurations.size(), 4u);
  int shifted = 0;
  for (const auto& c : r.configurations) {
    EXPECT_LT(pose_error(model, group, cell.support_points[5].target, c.q), 1e-9);
    shifted += c.q[0] < 0 ? 1 : 0;
  }
  EXPECT_EQ(shifted, 2);
}

TEST(Elmo, FlagsTheElbowSingularity) {
  const Cell& cell = testing::paper_cell();
  Eigen::VectorXd q(4);
  q << 1.0, 0.3, M_PI, 1.0;  // q3 = pi: upper arm and forearm folded
  const Pose X = tool_pose(cell.robot, cell.group, q);
  PoseTarget t;
  t.p_WT = X.translation();
  t.R_WT = X.linear();
  Rng rng(4);
  const IkResult r = ik_all_solutions(cell.robot, cell.group, t, cell.planner.ik, {q}, rng);
  ASSERT_FALSE(r.configurations.empty());
  bool flagged = false;
  for (const auto& c : r.configurations) flagged |= c.singular && std::abs(c.q[2] - M_PI) < 1e-4;
  EXPECT_TRUE(flagged);
}

TEST(Elmo, UnreachablePointsAreDiagnosed) {
  const Cell& cell = testing::paper_cell();
  auto target = [](double r, double zeta, double theta, double chi) {
    TaskPoint tp;
    tp.c = Eigen::Vector3d(r, zeta, theta);
    tp.o = Eigen::VectorXd::Constant(1, chi);
    return make_target(TaskCoordinates::kCylindrical, TaskOrientation::kHandAngle, tp);
  };
  {
    const PoseTarget t = target(1.5, 0.4, 1.0, 0.0);  // far beyond L2 + L3 + L4
    Rng rng(1);
    const IkResult r = ik_all_solutions(cell.robot, cell.group, t, cell.planner.ik, {}, rng);
    EXPECT_TRUE(r.configurations.empty());
    const auto d = diagnose_unreachable(cell.robot, cell.group, t, cell.planner.ik, r, rng);
    EXPECT_EQ(d.reason, Unreachability::kOutsideWorkspace);
    EXPECT_NE(d.message.find("outside the workspace"), std::string::npos);
    // In millimetres: the shoulder (at height L1) is √(1.5² + 0.05²) m from the target, the arm
    // reaches L2 + L3 + L4 from it.
    const double gap = std::hypot(1.5, 0.4 - testing::kL1) - (testing::kL2 + testing::kL3 + testing::kL4);
    EXPECT_NEAR(d.position_gap, gap, 1e-4) << d.message;
    EXPECT_NE(d.message.find("950.8 mm"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find(" mm beyond the arm's reach"), std::string::npos) << d.message;
  }
  {
    // Behind the column at r = -0.4 with the hand's y axis along e_θ(1.0): the position
    // is reachable by turning the column half a turn, the orientation only with the
    // shoulder beyond q2 = ±π/2.
    const PoseTarget t = target(-0.4, 0.45, 1.0, 0.0);
    Rng rng(1);
    const IkResult r = ik_all_solutions(cell.robot, cell.group, t, cell.planner.ik, {}, rng);
    EXPECT_TRUE(r.configurations.empty());
    const auto d = diagnose_unreachable(cell.robot, cell.group, t, cell.planner.ik, r, rng);
    EXPECT_EQ(d.reason, Unreachability::kOrientationOutsideJointLimits);
    EXPECT_NE(d.message.find("not with the required hand orientation"), std::string::npos) << d.message;
    EXPECT_LT(pose_error(cell.robot, cell.group, t, d.q_unlimited), 1e-9);
  }
  {
    // The column limited to [0, π/2]: a point at θ = π, 0.45 m out, needs q1 = π.
    std::string urdf = read_file(testing::source_path("cells/robots/paper_arm.urdf"));
    const std::string from = R"(<limit lower="0" upper="6.283185307179586" velocity="2.0" effort="60"/>)";
    urdf.replace(urdf.find(from), from.size(), R"(<limit lower="0" upper="1.5707963267948966" velocity="2.0" effort="60"/>)");
    const RobotModel model = parse_urdf(urdf, testing::source_path("cells/robots/x.urdf"));
    const PlanningGroup group = *make_planning_group(model, "tip");
    const PoseTarget t = target(0.45, 0.45, M_PI, 0.0);
    Rng rng(1);
    const IkResult r = ik_all_solutions(model, group, t, cell.planner.ik, {}, rng);
    EXPECT_TRUE(r.configurations.empty());
    const auto d = diagnose_unreachable(model, group, t, cell.planner.ik, r, rng);
    EXPECT_EQ(d.reason, Unreachability::kOutsideJointLimits);
    EXPECT_NE(d.message.find("q1 = "), std::string::npos) << d.message;
  }
}

TEST(Elmo, PositionOnlyTargetsGiveASampleOfTheSolutionSet) {
  // orientation: none leaves the hand free (dim L = 1): every returned q reaches
  // the point, and there are more than the two arm configurations.
  const Cell& cell = testing::paper_cell();
  PoseTarget t;
  t.p_WT = cell.support_points[5].target.p_WT;
  Rng rng(6);
  const IkResult r = ik_all_solutions(cell.robot, cell.group, t, cell.planner.ik, {}, rng);
  EXPECT_GT(r.configurations.size(), 2u);
  for (const auto& c : r.configurations) EXPECT_LT(pose_error(cell.robot, cell.group, t, c.q), 1e-9);
}

TEST(Elmo, IsDeterministicForASeed) {
  const Cell& cell = testing::paper_cell();
  Rng a(77), b(77);
  const IkResult ra = ik_all_solutions(cell.robot, cell.group, cell.support_points[3].target, cell.planner.ik, {}, a);
  const IkResult rb = ik_all_solutions(cell.robot, cell.group, cell.support_points[3].target, cell.planner.ik, {}, b);
  ASSERT_EQ(ra.configurations.size(), rb.configurations.size());
  for (std::size_t j = 0; j < ra.configurations.size(); ++j) {
    EXPECT_EQ(ra.configurations[j].q, rb.configurations[j].q);  // bit for bit
  }
}

}  // namespace
}  // namespace cellplan
