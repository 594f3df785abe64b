// The pipeline of a cell: timed selection, the delivered trajectory, drive torques.
#include "cellplan/planner.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cellplan/dynamics.h"
#include "cellplan/random.h"
#include "test_support.h"

namespace cellplan {
namespace {

TEST(Planner, TimedSelectionIsNeverSlowerThanTheProxy) {
  Rng rng(12);
  for (int trial = 0; trial < 12; ++trial) {
    Cell cell = testing::paper_cell();
    for (int a = 0; a < 4; ++a) cell.planner.velocity_limits[a] = rng.uniform(0.3, 2.0);
    if (trial % 2) cell.start.reset();
    cell.planner.metric = trial % 3 == 0 ? Metric::kEnergy : Metric::kTime;
    cell.planner.candidates = 8;
    const Plan timed = plan_cell(cell);
    cell.planner.selection = Selection::kProxy;
    const Plan proxy = plan_cell(cell);
    ASSERT_TRUE(timed.timing && proxy.timing);
    EXPECT_EQ(proxy.path.sequence, proxy.minpath.sequence);
    EXPECT_LE(timed.timing->trajectory.duration(), proxy.timing->trajectory.duration() + 1e-12) << "trial " << trial;
    EXPECT_EQ(timed.candidates.front().sequence, timed.minpath.sequence);  // k-best #1 is MINPATH's
  }
}

TEST(Planner, PaperPlanStaysWithinTheLimitsOnDenseSampling) {
  const Cell& cell = testing::paper_cell();
  const Plan plan = plan_cell(cell);
  ASSERT_TRUE(plan.timing);
  const Trajectory& tr = plan.timing->trajectory;
  Eigen::VectorXd q, qd, qdd;
  double peak = 0;
  for (int i = 0; i <= 100000; ++i) {
    tr.evaluate(tr.duration() * i / 100000, q, qd, qdd);
    peak = std::max(peak, qd.cwiseAbs().cwiseQuotient(cell.planner.velocity_limits).maxCoeff());
  }
  EXPECT_LE(peak, 1.0 + 1e-9);
  EXPECT_GT(peak, 0.9);  // and close to it: the drives are used
  EXPECT_GE(tr.duration(), plan.timing->initial_time_scale.back());
  // The support points are passed at the time scale's knots.
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    tr.evaluate(plan.timing->knot_of_support_point[k], q, qd, qdd);
    const double* qk = plan.graph.config(static_cast<int>(k), plan.path.sequence[k]);
    for (int a = 0; a < 4; ++a) EXPECT_NEAR(q[a], qk[a], 1e-12);
  }
}

TEST(Planner, TorquesAlongTheTrajectoryEqualTheLagrangeForm) {
  const Cell& cell = testing::paper_cell();
  const Plan plan = plan_cell(cell);
  ASSERT_FALSE(plan.samples.t.empty());
  EXPECT_EQ(plan.samples.t.size(), 10u * 10u + 1u);
  for (std::size_t i = 0; i < plan.samples.t.size(); i += 7) {
    const Eigen::VectorXd tau = inverse_dynamics_lagrange(cell.robot, plan.samples.q[i], plan.samples.qd[i],
                                                          plan.samples.qdd[i], cell.planner.dynamics.gravity);
    EXPECT_LT((tau - plan.samples.torque[i]).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((tau.cwiseProduct(plan.samples.qd[i]) - plan.samples.power[i]).cwiseAbs().maxCoeff(), 1e-9);
  }
  // At rest at the start the shoulder holds the arm against gravity.
  EXPECT_GT(std::abs(plan.samples.torque.front()[1]), 1.0);
  EXPECT_TRUE(plan.dynamics.exceedances.empty());
  for (int a = 0; a < 4; ++a) EXPECT_LE(plan.dynamics.peak_torque[a], cell.group.limits.effort()[a]);
}

TEST(Planner, GearRatiosScaleTheDriveMoments) {
  Cell cell = testing::paper_cell();
  const Plan direct = plan_cell(cell);
  cell.planner.dynamics.gear_ratios = Eigen::Vector4d(100, 160, 120, 50);
  const Plan geared = plan_cell(cell);
  for (std::size_t i = 0; i < direct.samples.t.size(); i += 13) {
    EXPECT_LT((direct.samples.torque[i].cwiseQuotient(cell.planner.dynamics.gear_ratios) - geared.samples.torque[i])
                  .cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Planner, TorqueExceedanceIsReportedPlainly) {
  Cell cell = testing::paper_cell();
  const JointLimits& L = cell.group.limits;
  Eigen::VectorXd effort = L.effort();
  effort[1] = 5.0;  // the shoulder needs about 12 N·m
  cell.group.limits = JointLimits(L.names(), L.lower(), L.upper(), L.velocity(), effort);
  const Plan plan = plan_cell(cell);
  ASSERT_EQ(plan.dynamics.exceedances.size(), 1u);
  const TorqueExceedance& e = plan.dynamics.exceedances.front();
  EXPECT_EQ(e.joint, 1);
  EXPECT_GT(std::abs(e.torque), 5.0);
  EXPECT_DOUBLE_EQ(e.limit, 5.0);
  EXPECT_GE(e.time, 0.0);
  EXPECT_LE(e.time, plan.timing->trajectory.duration());
  bool warned = false;
  for (const std::string& w : plan.warnings) warned |= w.find("drive torque of q2") != std::string::npos && w.find("above its effort limit 5") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(Planner, SingleSupportPointPlansAZeroDurationMotion) {
  Cell cell = testing::paper_cell();
  cell.support_points.resize(1);
  const Plan plan = plan_cell(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  ASSERT_TRUE(plan.timing);
  EXPECT_EQ(plan.timing->trajectory.duration(), 0.0);
  EXPECT_EQ(plan.samples.t.size(), 1u);
  bool noted = false;
  for (const std::string& w : plan.warnings) noted |= w.find("single support point") != std::string::npos;
  EXPECT_TRUE(noted);
}

}  // namespace
}  // namespace cellplan
