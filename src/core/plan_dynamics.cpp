#include "cellplan/plan_dynamics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cellplan/dynamics.h"
#include "cellplan/holding.h"

namespace cellplan {

void trajectory_dynamics(const PlanningProblem& problem, const TimingResult& timing, TrajectorySamples& samples,
                         DynamicsSummary& summary) {
  const Cell& cell = problem.cell;
  const RobotModel& model = cell.robot;
  const PlanningGroup& group = cell.group;
  const int n = group.dof();
  const DynamicsOptions& opt = problem.planner.dynamics;
  const Eigen::VectorXd ratios = opt.gear_ratios.size() == n ? opt.gear_ratios : Eigen::VectorXd::Ones(n);
  RneaData data(model);
  // While the part is carried, the TCP link carries its mass too.
  const RobotModel loaded = robot_with_part(cell);
  RneaData loaded_data(loaded);
  auto carried_at = [&](double t) {
    for (const auto& [t0, t1] : timing.carrying) {
      if (t >= t0 && t < t1) return true;  // from the closed gripper until it has opened
    }
    return false;
  };
  Eigen::VectorXd q, qd, qdd;
  Eigen::VectorXd Q = group.q_home, Qd = Eigen::VectorXd::Zero(model.dof), Qdd = Eigen::VectorXd::Zero(model.dof);
  auto joint_torque = [&](double t) -> Eigen::VectorXd {
    timing.trajectory.evaluate(t, q, qd, qdd);
    for (int i = 0; i < n; ++i) {
      const int qi = group.q_indices[static_cast<std::size_t>(i)];
      Q[qi] = q[i];
      Qd[qi] = qd[i];
      Qdd[qi] = qdd[i];
    }
    const bool carried = cell.part && carried_at(t);
    const Eigen::VectorXd& full = carried ? inverse_dynamics_rnea(loaded, Q, Qd, Qdd, opt.gravity, loaded_data)
                                          : inverse_dynamics_rnea(model, Q, Qd, Qdd, opt.gravity, data);
    Eigen::VectorXd tau(n);
    for (int i = 0; i < n; ++i) tau[i] = full[group.q_indices[static_cast<std::size_t>(i)]];
    return tau;
  };

  samples = TrajectorySamples{};
  for (double t : output_sample_times(problem, timing)) {
    const Eigen::VectorXd tau = joint_torque(t);
    samples.t.push_back(t);
    samples.q.push_back(q);
    samples.qd.push_back(qd);
    samples.qdd.push_back(qdd);
    samples.torque.push_back(drive_moments(tau, ratios));
    samples.power.push_back(tau.cwiseProduct(qd));
  }

  summary = DynamicsSummary{};
  summary.peak_torque = Eigen::VectorXd::Zero(n);
  summary.peak_drive_moment = Eigen::VectorXd::Zero(n);
  summary.peak_power = Eigen::VectorXd::Zero(n);
  summary.peak_time.assign(static_cast<std::size_t>(n), 0.0);
  std::vector<double> peak_signed(static_cast<std::size_t>(n), 0.0);
  std::vector<double> times = sample_times_between(timing.knot_of_support_point, opt.peak_samples);
  // The time-optimal motion switches s̈ at its grid points: the torques peak there.
  times.insert(times.end(), timing.topp.profile_t.begin(), timing.topp.profile_t.end());
  std::sort(times.begin(), times.end());
  for (double t : times) {
    const Eigen::VectorXd tau = joint_torque(t);
    for (int a = 0; a < n; ++a) {
      if (std::abs(tau[a]) > summary.peak_torque[a]) {
        summary.peak_torque[a] = std::abs(tau[a]);
        summary.peak_time[static_cast<std::size_t>(a)] = t;
        peak_signed[static_cast<std::size_t>(a)] = tau[a];
      }
      summary.peak_drive_moment[a] = std::max(summary.peak_drive_moment[a], std::abs(tau[a] / ratios[a]));
      summary.peak_power[a] = std::max(summary.peak_power[a], std::abs(tau[a] * qd[a]));
    }
  }
  for (int a = 0; a < n; ++a) {
    // The joint-side limit in force: the drive-moment limit times the gear ratio when the
    // timing respects one, else the URDF's effort.
    const double limit = opt.drive_moment_limits && std::isfinite((*opt.drive_moment_limits)[a])
                             ? (*opt.drive_moment_limits)[a] * ratios[a]
                             : group.limits.effort()[a];
    if (summary.peak_torque[a] > limit * (1 + 1e-9)) {
      summary.exceedances.push_back({a, summary.peak_time[static_cast<std::size_t>(a)], peak_signed[static_cast<std::size_t>(a)], limit});
    }
  }
}

void minimum_clearance(const Plan& plan, const MotionCheckResult& check, FeasibilityChecker& checker,
                       CollisionSummary& collision) {
  // The closest approach the continuous check measured (it measures densely where bodies
  // are close), and the exact distances at the knots.
  collision.min_clearance = check.closest;
  collision.min_clearance_time = check.closest_time;
  std::vector<ClosestApproach> approaches = check.approaches;
  for (std::size_t k = 0; k < plan.timing->knot_of_support_point.size(); ++k) {
    const ContactReport c = checker.proximity(
        Eigen::Map<const Eigen::VectorXd>(plan.graph.config(static_cast<int>(k), plan.path.sequence[k]), plan.graph.dof),
        node_holding(plan.points[k].point));
    if (c.distance < collision.min_clearance.distance) {
      collision.min_clearance = c;
      collision.min_clearance_time = plan.timing->knot_of_support_point[k];
    }
    if (std::isfinite(c.distance)) merge_approaches(approaches, {{c, plan.timing->knot_of_support_point[k]}});
  }
  collision.min_clearance.collision = collision.min_clearance.distance <= collision.min_clearance.clearance + 1e-5;
  if (approaches.size() > kReportedApproaches) approaches.resize(kReportedApproaches);
  for (ClosestApproach& a : approaches) a.contact.collision = a.contact.distance <= a.contact.clearance + 1e-5;
  collision.closest_approaches = std::move(approaches);
}

std::vector<std::string> plan_warnings(const PlanningProblem& problem, const Plan& plan) {
  const Cell& cell = problem.cell;
  std::vector<std::string> out = cell.robot.warnings;  // an unknown effort, missing inertials
  const TimingResult& timing = *plan.timing;
  for (const std::string& note : timing.notes) out.push_back(note);
  if (timing.sotos.rescaled) out.push_back("SOTOS reached its iteration cap; a uniform rescale met the limits");
  if (timing.method == TimingMethod::kTopp) {
    const bool acceleration = problem.planner.timing.acceleration_limits.has_value();
    const bool torque = problem.planner.dynamics.drive_moment_limits.has_value();
    if (!acceleration && !torque) {
      out.push_back("no acceleration or torque limits: the cycle time is kinematic only (velocity limits), and the "
                    "motion starts and stops with a jump in joint velocity");
    }
    if (timing.topp.slowdown > 1 + 1e-12 && problem.planner.timing.output_period <= 0) {
      std::ostringstream msg;
      msg << "the time-optimal timing needed a uniform slow-down by " << timing.topp.slowdown << " to meet every limit exactly";
      out.push_back(msg.str());
    }
  }
  if (plan.insertions > 0) out.push_back(std::to_string(plan.insertions) + " support point(s) inserted");
  for (const TorqueExceedance& e : plan.dynamics.exceedances) {
    std::ostringstream msg;
    msg << "drive torque of " << cell.group.joint_names[static_cast<std::size_t>(e.joint)] << " reaches " << e.torque
        << " N·m at t = " << e.time << " s, above its effort limit " << e.limit << " N·m by "
        << 100.0 * (std::abs(e.torque) / e.limit - 1.0) << " %";
    out.push_back(msg.str());
  }
  return out;
}

}  // namespace cellplan
