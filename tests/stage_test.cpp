// The planner's stages tested as stages (issue 33): each called on a hand-built state —
// ELMO's points of the paper cell, the graph built from them, a delivered plan altered by
// hand — and its result checked against an independent computation, not against a whole
// plan. The motion check's stage test is MotionCheckStage.* (collision_planner_test.cpp).
// Dynamics and diagnosis likewise: the torques against the Lagrange form, the message of
// a blocked point from hand-built contact reports.
#include <cmath>

#include <gtest/gtest.h>

#include "cellplan/candidates.h"
#include "cellplan/collision_scene.h"
#include "cellplan/delivery_check.h"
#include "cellplan/diagnosis.h"
#include "cellplan/dynamics.h"
#include "cellplan/elmo.h"
#include "cellplan/feasible_graph.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/insertion.h"
#include "cellplan/output_records.h"
#include "cellplan/plan_dynamics.h"
#include "cellplan/planner.h"
#include "test_support.h"

namespace cellplan {
namespace {

bool contains(const std::vector<std::string>& lines, const std::string& part) {
  for (const std::string& l : lines) {
    if (l.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(InsertionStage, TheMidpointOfCSolvedFromBothNeighboursAndNotPlacedByTheStage) {
  const Cell& cell = testing::paper_cell();
  const std::vector<SupportPointResult> points = elmo(PlanningProblem(cell));
  ASSERT_EQ(points.size(), cell.support_points.size());
  const int k = 3;
  const InsertedPoint ins = inserted_point(PlanningProblem(cell), points, k, 7, nullptr);
  const SupportPoint& p = ins.point.point;
  EXPECT_EQ(p.label, "I7");  // the plan's 7th insertion
  EXPECT_TRUE(p.inserted);
  EXPECT_STREQ(support_point_kind(p), "inserted");
  EXPECT_DOUBLE_EQ(p.lambda, 0.5 * (points[k].point.lambda + points[k + 1].point.lambda));
  EXPECT_EQ(p.carrying, points[k].point.carrying);
  EXPECT_EQ(ins.node_checks, 0);  // no checker: nothing checked
  EXPECT_TRUE(ins.point.contacts.empty());
  // Every configuration reaches the new target: FK(IK(x)) = x.
  ASSERT_FALSE(ins.point.ik.configurations.empty());
  for (const Configuration& c : ins.point.ik.configurations) {
    const Pose X = tool_pose(cell.robot, cell.group, c.q);
    EXPECT_LT((X.translation() - p.target.p_WT).norm(), 1e-9);
    if (p.target.R_WT) {
      EXPECT_LT((X.linear() - *p.target.R_WT).norm(), 1e-9);
    }
  }
  // The stage returns the point; the points it read are the caller's to change.
  EXPECT_EQ(points.size(), cell.support_points.size());
  // Its own random stream: the same number, the same point.
  const InsertedPoint again = inserted_point(PlanningProblem(cell), points, k, 7, nullptr);
  ASSERT_EQ(again.point.ik.configurations.size(), ins.point.ik.configurations.size());
  for (std::size_t i = 0; i < again.point.ik.configurations.size(); ++i) {
    EXPECT_EQ(again.point.ik.configurations[i].q, ins.point.ik.configurations[i].q);
  }
  // With a checker every configuration gets its contact report.
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const InsertedPoint checked = inserted_point(PlanningProblem(cell), points, k, 7, &checker);
  EXPECT_EQ(checked.point.contacts.size(), checked.point.ik.configurations.size());
  EXPECT_GT(checked.node_checks, 0);
}

TEST(CandidateSelectionStage, ChoosesTheFastestTimedSequenceAsTimingItAloneSays) {
  const Cell& cell = testing::paper_cell();
  const std::vector<SupportPointResult> points = elmo(PlanningProblem(cell));
  FeasibleGraph fg = make_feasible_graph(points, cell.group.dof());
  const EdgeMetric metric = make_edge_metric(cell.planner.metric, cell.planner.velocity_limits, cell.planner.energy_coefficients);
  const std::optional<int> start = start_configuration(cell.start, points.front());
  const MinPathResult mp = feasible_min_path(fg, metric, start, nullptr, false);
  ASSERT_TRUE(mp.found);
  const CandidateSelection sel = select_candidate(PlanningProblem(cell), fg, mp, start, metric, nullptr);
  ASSERT_GE(sel.chosen, 0);
  ASSERT_GT(sel.candidates.size(), 1u);
  // MINPATH's optimum first, as the best of the k best.
  EXPECT_EQ(sel.candidates.front().kind, CandidateKind::kKBest);
  EXPECT_EQ(sel.candidates.front().rank, 1);
  EXPECT_EQ(sel.candidates.front().sequence, mp.sequence);
  const CandidateTiming& chosen = sel.candidates[static_cast<std::size_t>(sel.chosen)];
  EXPECT_TRUE(chosen.respects_start);
  for (const CandidateTiming& c : sel.candidates) {
    // Each candidate's duration is what the timing stage gives its sequence alone.
    const TimingResult t = time_sequence(PlanningProblem(cell), fg.graph, c.sequence, TimingDetail::kRanking);
    ASSERT_TRUE(t.ok) << t.message;
    EXPECT_EQ(c.duration, t.duration);
    EXPECT_DOUBLE_EQ(c.gain, (c.duration - chosen.duration) / chosen.duration);
    if (c.respects_start) {
      EXPECT_LE(chosen.duration, c.duration);
    }
    // (3.1) is a lower bound of any timing of the sequence.
    EXPECT_LE(c.time_scale_duration, c.duration * (1 + 1e-12));
  }
  // The paper's way: MINPATH's optimum is planned, the pure configuration sequences
  // timed beside it for the comparison, no k best.
  // (An option of the run, not a copy of the cell.)
  PlanningProblem proxy(cell);
  proxy.planner.selection = Selection::kProxy;
  const CandidateSelection paper = select_candidate(proxy, fg, mp, start, metric, nullptr);
  ASSERT_EQ(paper.chosen, 0);
  EXPECT_EQ(paper.candidates[0].kind, CandidateKind::kMinPath);
  EXPECT_EQ(paper.candidates[0].sequence, mp.sequence);
  for (std::size_t i = 1; i < paper.candidates.size(); ++i) EXPECT_EQ(paper.candidates[i].kind, CandidateKind::kPureConfiguration);
}

TEST(DeliveryCheckStage, NamesTheLimitAnAlteredMotionBreaks) {
  const Cell& cell = testing::paper_cell();
  const Plan plan = plan_cell(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  EXPECT_TRUE(delivery_violations(PlanningProblem(cell), plan).empty());
  // The same motion against halved velocity limits: over by up to 100 %.
  PlanningProblem slower(cell);
  slower.planner.velocity_limits *= 0.5;
  const std::vector<std::string> v = delivery_violations(slower, plan);
  ASSERT_FALSE(v.empty());
  EXPECT_TRUE(contains(v, "exceeds the velocity limit of " + cell.group.joint_names[0])) << v.front();
  // A position range the motion leaves.
  Cell narrow = cell;
  const JointLimits& L = cell.group.limits;
  Eigen::VectorXd upper = L.upper();
  upper[0] = plan.points.front().ik.configurations.front().q[0] + 1e-3;
  narrow.group.limits = JointLimits(cell.group.joint_names, L.lower(), upper, L.velocity(), L.effort());
  EXPECT_TRUE(contains(delivery_violations(PlanningProblem(narrow), plan), "leaves the position range of " + cell.group.joint_names[0]));
  // A number that is not one.
  Plan broken = plan;
  broken.samples.qd[1][0] = std::nan("");
  EXPECT_TRUE(contains(delivery_violations(PlanningProblem(cell), broken), "not finite"));
  // Nothing timed, nothing to deliver.
  Plan untimed = plan;
  untimed.timing.reset();
  EXPECT_TRUE(delivery_violations(PlanningProblem(cell), untimed).empty());
}

TEST(DynamicsStage, TheDriveTorquesAlongTheMotionAreTheLagrangeForms) {
  // The stage computes them by RNEA; the Lagrange form (4.1)-(4.2) is the independent one.
  const Cell& cell = testing::paper_cell();
  const Plan plan = plan_cell(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  TrajectorySamples s;
  DynamicsSummary summary;
  trajectory_dynamics(PlanningProblem(cell), *plan.timing, s, summary);
  ASSERT_GT(s.t.size(), 10u);
  const int n = cell.group.dof();
  const Eigen::VectorXd& ratios = cell.planner.dynamics.gear_ratios;
  Eigen::VectorXd largest = Eigen::VectorXd::Zero(n);
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    Eigen::VectorXd q, qd, qdd;
    plan.timing->trajectory.evaluate(s.t[i], q, qd, qdd);
    EXPECT_LT((s.q[i] - q).cwiseAbs().maxCoeff(), 1e-12);
    const Eigen::VectorXd tau = inverse_dynamics_lagrange(cell.robot, cell.group.to_full(q), cell.group.to_full(qd) - cell.group.to_full(Eigen::VectorXd::Zero(n)),
                                                          cell.group.to_full(qdd) - cell.group.to_full(Eigen::VectorXd::Zero(n)), cell.planner.dynamics.gravity);
    for (int a = 0; a < n; ++a) {
      const double joint = tau[cell.group.q_indices[static_cast<std::size_t>(a)]];
      EXPECT_NEAR(s.torque[i][a], joint / ratios[a], 1e-8 * (1 + std::abs(joint))) << "t = " << s.t[i] << ", joint " << a + 1;
      EXPECT_NEAR(s.power[i][a], joint * qd[a], 1e-8 * (1 + std::abs(joint * qd[a])));
      largest[a] = std::max(largest[a], std::abs(joint));
    }
  }
  // The peaks are taken on a denser grid than the samples: never below them.
  for (int a = 0; a < n; ++a) EXPECT_GE(summary.peak_torque[a], largest[a] * (1 - 1e-12)) << "joint " << a + 1;
}

TEST(DiagnosisStage, EveryPairOfABlockedPointIsNamedWithTheConfigurationsItBlocks) {
  SupportPointResult p;
  p.point.label = "P6";
  const ContactReport hand{true, 0.0, "hand", "crate", 0.01}, arm{true, 0.004, "forearm", "bin", 0.01};
  EXPECT_EQ(all_configurations_collide(p, {{hand, arm}, {hand}}),
            "support point P6: every configuration collides: hand / crate (in all 2 of 2 configurations, touching); "
            "forearm / bin (in 1 of 2 configurations, within the clearance)");
}

TEST(PlanningProblemRun, OtherPointsAndStartOverTheCellPlanAsACellWithThemDoes) {
  // A run over the loaded cell (no copy of it) with its own support points, start and
  // options gives the plan that a whole cell with those values gives, bit for bit.
  const Cell& cell = testing::paper_cell();
  const std::vector<SupportPoint> points(cell.support_points.begin() + 2, cell.support_points.begin() + 7);
  const Plan whole = plan_cell(cell);
  ASSERT_EQ(whole.status, PlanStatus::kSuccess);
  const Eigen::VectorXd start = whole.points[2].ik.configurations.back().q;
  PlanningProblem run(cell, points, start);
  run.planner.selection = Selection::kProxy;
  Cell copied = cell;
  copied.support_points = points;
  copied.start = start;
  copied.planner.selection = Selection::kProxy;
  const Plan a = plan_cell(run), b = plan_cell(copied);
  ASSERT_EQ(a.status, PlanStatus::kSuccess);
  ASSERT_EQ(a.points.size(), points.size() + static_cast<std::size_t>(a.insertions));
  EXPECT_EQ(a.path.sequence, b.path.sequence);
  EXPECT_EQ(a.start_index, b.start_index);
  ASSERT_TRUE(a.timing && b.timing);
  EXPECT_EQ(a.timing->duration, b.timing->duration);
  EXPECT_EQ(a.timing->trajectory.coefficients, b.timing->trajectory.coefficients);
  EXPECT_EQ(a.dynamics.peak_torque, b.dynamics.peak_torque);
  // The run's options, not the cell's, were used: the cell selects by timing and starts
  // nowhere in particular.
  EXPECT_EQ(a.candidates.size(), b.candidates.size());
  EXPECT_EQ(a.candidates.front().kind, CandidateKind::kMinPath);
  EXPECT_EQ(*a.start_index, start_configuration(start, a.points.front()));
}

}  // namespace
}  // namespace cellplan
