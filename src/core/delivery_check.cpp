#include "cellplan/delivery_check.h"

#include <cmath>
#include <sstream>

#include "cellplan/polynomial.h"

namespace cellplan {
namespace {

bool finite(const Eigen::VectorXd& v) { return v.allFinite(); }

std::string percent_over(double ratio) {
  std::ostringstream o;
  o.precision(4);
  o << 100 * (ratio - 1) << " %";
  return o.str();
}

}  // namespace

std::vector<std::string> delivery_violations(const PlanningProblem& problem, const Plan& plan) {
  const Cell& cell = problem.cell;
  std::vector<std::string> out;
  if (!plan.timing) return out;
  const TimingResult& tm = *plan.timing;
  const Trajectory& tr = tm.trajectory;
  const int n = cell.group.dof();
  const std::vector<std::string>& names = cell.group.joint_names;
  // Every number of the motion and its samples finite.
  bool numbers = std::isfinite(tm.duration);
  for (double c : tr.coefficients) numbers = numbers && std::isfinite(c);
  for (double t : tr.t) numbers = numbers && std::isfinite(t);
  const TrajectorySamples& s = plan.samples;
  for (std::size_t i = 0; i < s.t.size() && numbers; ++i) {
    numbers = std::isfinite(s.t[i]) && finite(s.q[i]) && finite(s.qd[i]) && finite(s.qdd[i]) && finite(s.torque[i]) &&
              finite(s.power[i]);
  }
  numbers = numbers && finite(plan.dynamics.peak_torque) && finite(plan.dynamics.peak_drive_moment);
  if (!numbers) {
    out.push_back("the timed motion holds numbers that are not finite (a limit or option makes the timing overflow)");
    return out;
  }
  const char* why = tm.method == TimingMethod::kSotos && !problem.planner.timing.check_quintic
                        ? " (timing mode 'paper' checks only the cubic spline)"
                    : tm.method == TimingMethod::kSotos && problem.planner.timing.check == TimingOptions::Check::kSampled
                        ? " (timing check 'sampled' looks at Z points per interval only)"
                        : "";
  auto over = [&](const std::string& what, int a, double ratio) {
    out.push_back("the delivered trajectory exceeds the " + what + " of " + names[static_cast<std::size_t>(a)] + " by " +
                  percent_over(ratio) + why);
  };
  const double tol = 1e-9;
  // Positions: the exact range of every piece.
  const JointLimits& L = cell.group.limits;
  for (int a = 0; a < n; ++a) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    if (tr.num_pieces() == 0 && !tr.coefficients.empty()) lo = hi = tr.coefficients[static_cast<std::size_t>(a) * static_cast<std::size_t>(tr.order)];
    for (int k = 0; k < tr.num_pieces(); ++k) {
      double plo, phi;
      polynomial_range(tr.coeffs(k, a), tr.order, tr.t[static_cast<std::size_t>(k + 1)] - tr.t[static_cast<std::size_t>(k)], 0, plo, phi);
      lo = std::min(lo, plo);
      hi = std::max(hi, phi);
    }
    const double span = std::max(1.0, std::abs(L.upper()[a]) + std::abs(L.lower()[a]));
    if (hi > L.upper()[a] + tol * span || lo < L.lower()[a] - tol * span) {
      out.push_back("the delivered trajectory leaves the position range of " + names[static_cast<std::size_t>(a)] + why);
    }
  }
  const DerivativeMaxima m = derivative_maxima(tr);
  for (int a = 0; a < n; ++a) {
    const double rv = m.velocity[a] / problem.planner.velocity_limits[a];
    if (rv > 1 + tol) over("velocity limit", a, rv);
    if (problem.planner.timing.acceleration_limits) {
      const double ra = m.acceleration[a] / (*problem.planner.timing.acceleration_limits)[a];
      if (ra > 1 + tol) over("acceleration limit", a, ra);
    }
    if (problem.planner.timing.jerk_limits) {
      const double rj = m.jerk[a] / (*problem.planner.timing.jerk_limits)[a];
      if (rj > 1 + tol || !m.acceleration_continuous) over("jerk limit", a, std::max(rj, 1.0));
    }
  }
  // Drive moments the timing promised to respect, at the samples and the peak grid.
  const DynamicsOptions& d = problem.planner.dynamics;
  if (tm.method == TimingMethod::kTopp && d.drive_moment_limits) {
    for (int a = 0; a < n; ++a) {
      const double limit = (*d.drive_moment_limits)[a];
      if (!std::isfinite(limit)) continue;
      const double r = plan.dynamics.peak_drive_moment[a] / limit;
      if (r > 1 + tol) over("drive-moment limit", a, r);
    }
  }
  return out;
}

}  // namespace cellplan
