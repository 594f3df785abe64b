// The limit soak: seeded random plans of the paper's cell through the whole pipeline,
// with every timing method and option — SOTOS's sampled check and paper mode included —
// and random limits. A plan that succeeds (exit 0) must meet every limit it claims,
// checked independently on the delivered trajectory; one that would break a limit must
// say so (status limits_exceeded), never succeed. CELLPLAN_PLAN_SOAK sets the count.
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "cellplan/planner.h"
#include "cellplan/polynomial.h"
#include "cellplan/random.h"
#include "test_support.h"

namespace cellplan {
namespace {

int soak_count() {
  const char* v = std::getenv("CELLPLAN_PLAN_SOAK");
  return v ? std::max(1, std::atoi(v)) : 10000;
}

/// The largest ratio of the delivered motion to each limit the cell claims.
double worst_ratio(const Cell& cell, const Plan& plan) {
  const Trajectory& tr = plan.timing->trajectory;
  const DerivativeMaxima m = derivative_maxima(tr);
  double worst = 0;
  const int n = cell.group.dof();
  for (int a = 0; a < n; ++a) {
    worst = std::max(worst, m.velocity[a] / cell.planner.velocity_limits[a]);
    if (cell.planner.timing.acceleration_limits) worst = std::max(worst, m.acceleration[a] / (*cell.planner.timing.acceleration_limits)[a]);
    if (cell.planner.timing.jerk_limits) worst = std::max(worst, m.jerk[a] / (*cell.planner.timing.jerk_limits)[a]);
    if (cell.planner.timing.method == TimingMethod::kTopp && cell.planner.dynamics.drive_moment_limits) {
      worst = std::max(worst, plan.dynamics.peak_drive_moment[a] / (*cell.planner.dynamics.drive_moment_limits)[a]);
    }
    // Positions: the exact range of every piece.
    for (int k = 0; k < tr.num_pieces(); ++k) {
      double lo, hi;
      polynomial_range(tr.coeffs(k, a), tr.order, tr.t[static_cast<std::size_t>(k + 1)] - tr.t[static_cast<std::size_t>(k)], 0, lo, hi);
      if (hi > cell.group.limits.upper()[a] + 1e-9 || lo < cell.group.limits.lower()[a] - 1e-9) worst = std::max(worst, 2.0);
    }
  }
  return worst;
}

TEST(PlanSoak, NoPlanSucceedsWithABrokenLimit) {
  const int count = soak_count();
  Rng rng(1215);
  int success = 0, refused = 0, other = 0, sampled = 0, sampled_refused = 0, positions_refused = 0;
  for (int trial = 0; trial < count; ++trial) {
    Cell cell = testing::paper_cell();
    PlannerOptions& p = cell.planner;
    p.candidates = 1 + static_cast<int>(rng.next() % 4);
    for (int a = 0; a < 4; ++a) p.velocity_limits[a] = rng.uniform(0.2, 3.0);
    if (rng.uniform() < 0.5) cell.start.reset();
    p.metric = rng.uniform() < 0.2 ? Metric::kEnergy : Metric::kTime;
    if (rng.uniform() < 0.7) {
      p.timing.acceleration_limits = Eigen::VectorXd(4);
      for (int a = 0; a < 4; ++a) (*p.timing.acceleration_limits)[a] = rng.uniform(0.2, 20.0);
    }
    const bool topp = rng.uniform() < 0.5;
    p.timing.method = topp ? TimingMethod::kTopp : TimingMethod::kSotos;
    p.dynamics.drive_moment_limits.reset();
    if (topp) {
      if (rng.uniform() < 0.5) {
        p.dynamics.drive_moment_limits = Eigen::VectorXd(4);
        for (int a = 0; a < 4; ++a) (*p.dynamics.drive_moment_limits)[a] = cell.group.limits.effort()[a] * rng.uniform(0.2, 1.5);
      }
      if (trial % 200 == 3) {
        p.timing.jerk_limits = Eigen::VectorXd(4);
        for (int a = 0; a < 4; ++a) (*p.timing.jerk_limits)[a] = rng.uniform(10.0, 500.0);
      }
      if (rng.uniform() < 0.1) p.timing.output_period = 0.004 * (1 + static_cast<int>(rng.next() % 3));
    } else {
      p.timing.rule = rng.uniform() < 0.5 ? TimingOptions::StretchRule::kFixed : TimingOptions::StretchRule::kExceedance;
      p.timing.check_quintic = rng.uniform() < 0.8;
      p.timing.quintic_ends = rng.uniform() < 0.8;
      if (rng.uniform() < 0.3) {
        p.timing.check = TimingOptions::Check::kSampled;
        p.timing.z_steps = 1 + static_cast<int>(rng.next() % 12);
      }
    }
    const bool is_sampled = !topp && (p.timing.check == TimingOptions::Check::kSampled || !p.timing.check_quintic);
    sampled += is_sampled ? 1 : 0;
    const Plan plan = plan_cell(cell);
    if (plan.status == PlanStatus::kSuccess) {
      ++success;
      ASSERT_TRUE(plan.timing) << "trial " << trial;
      const double w = worst_ratio(cell, plan);
      EXPECT_LE(w, 1 + 1e-9) << "trial " << trial << ": a successful plan exceeds a limit";
      for (const auto& q : plan.samples.qd) ASSERT_TRUE(q.allFinite()) << "trial " << trial;
      for (const auto& t : plan.samples.torque) ASSERT_TRUE(t.allFinite()) << "trial " << trial;
    } else if (plan.status == PlanStatus::kLimitsExceeded) {
      ++refused;
      sampled_refused += is_sampled ? 1 : 0;
      ASSERT_FALSE(plan.diagnosis.empty());
      const std::string& why = plan.diagnosis.front();
      const bool position = why.find("leaves the position range") != std::string::npos;
      EXPECT_TRUE(position || why.find("exceeds") != std::string::npos) << why;
      // SOTOS fixes the spline by the time scale and never looks at the joint ranges (the
      // paper's points lie well inside them), so its spline may overshoot one between
      // points; otherwise only its sampled or cubic-only checks may miss a limit.
      positions_refused += position ? 1 : 0;
      EXPECT_TRUE(is_sampled || (!topp && position)) << "trial " << trial << ": " << why;
    } else {
      ++other;  // limits that allow no motion (a drive too weak to hold the arm): diagnosed
      ASSERT_FALSE(plan.diagnosis.empty());
    }
  }
  EXPECT_GT(success, count / 2);
  EXPECT_GT(sampled_refused, 0);  // the paper's checks do miss peaks, and are caught
  RecordProperty("plans", count);
  RecordProperty("succeeded", success);
  RecordProperty("refused_limits_exceeded", refused);
  RecordProperty("no_motion_allowed", other);
  RecordProperty("refused_sotos_position_range", positions_refused);
  RecordProperty("sampled_or_paper_mode", sampled);
}

}  // namespace
}  // namespace cellplan
