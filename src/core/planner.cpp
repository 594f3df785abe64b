#include "cellplan/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace cellplan {
namespace {

class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

/// Index in `configs` nearest (Euclidean in joint space) to q.
int nearest(const std::vector<Configuration>& configs, const Eigen::VectorXd& q) {
  int best = -1;
  double best_d = HUGE_VAL;
  for (std::size_t j = 0; j < configs.size(); ++j) {
    const double d = (configs[j].q - q).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(j);
    }
  }
  return best;
}

}  // namespace

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kUnreachable: return "unreachable";
    case PlanStatus::kNoSequence: return "no_sequence";
  }
  return "?";
}

std::vector<SupportPointResult> elmo(const Cell& cell) {
  std::vector<SupportPointResult> out;
  out.reserve(cell.support_points.size());
  std::vector<Eigen::VectorXd> seeds;
  for (std::size_t k = 0; k < cell.support_points.size(); ++k) {
    SupportPointResult r;
    r.point = cell.support_points[k];
    Rng rng(derive_seed(cell.planner.seed, k));
    r.ik = ik_all_solutions(cell.robot, cell.group, r.point.target, cell.planner.ik, seeds, rng);
    if (r.ik.configurations.empty()) {
      r.diagnosis = diagnose_unreachable(cell.robot, cell.group, r.point.target, cell.planner.ik,
                                         r.ik, rng);
    }
    if (cell.planner.continuation) {
      seeds.clear();
      for (const Configuration& c : r.ik.configurations) seeds.push_back(c.q);
    }
    out.push_back(std::move(r));
  }
  return out;
}

TimeScalingResult time_scale_sequence(const Cell& cell, const ConfigurationGraph& graph,
                                      const std::vector<int>& sequence) {
  std::vector<Eigen::VectorXd> q;
  q.reserve(sequence.size());
  for (std::size_t k = 0; k < sequence.size(); ++k) {
    q.push_back(Eigen::Map<const Eigen::VectorXd>(graph.config(static_cast<int>(k), sequence[k]), graph.dof));
  }
  return time_scale(q, cell.planner.velocity_limits, cell.planner.timing);
}

void trajectory_dynamics(const Cell& cell, const TimeScalingResult& timing, TrajectorySamples& samples,
                         DynamicsSummary& summary) {
  const RobotModel& model = cell.robot;
  const PlanningGroup& group = cell.group;
  const int n = group.dof();
  const DynamicsOptions& opt = cell.planner.dynamics;
  const Eigen::VectorXd ratios = opt.gear_ratios.size() == n ? opt.gear_ratios : Eigen::VectorXd::Ones(n);
  RneaData data(model);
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
    const Eigen::VectorXd& full = inverse_dynamics_rnea(model, Q, Qd, Qdd, opt.gravity, data);
    Eigen::VectorXd tau(n);
    for (int i = 0; i < n; ++i) tau[i] = full[group.q_indices[static_cast<std::size_t>(i)]];
    return tau;
  };

  samples = TrajectorySamples{};
  for (double t : timing.trajectory.sample_times(cell.planner.timing.output_samples)) {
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
  for (double t : timing.trajectory.sample_times(opt.peak_samples)) {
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
    const double limit = group.limits.effort()[a];
    if (summary.peak_torque[a] > limit) {
      summary.exceedances.push_back({a, summary.peak_time[static_cast<std::size_t>(a)], peak_signed[static_cast<std::size_t>(a)], limit});
    }
  }
}

Plan plan_cell(const Cell& cell) {
  Plan plan;
  Stopwatch total;

  Stopwatch t_elmo;
  plan.points = elmo(cell);
  plan.timings.push_back({"elmo", t_elmo.ms()});

  for (const SupportPointResult& p : plan.points) {
    if (p.diagnosis) {
      plan.status = PlanStatus::kUnreachable;
      plan.diagnosis.push_back("support point " + p.point.label + " (lambda = " +
                               std::to_string(p.point.lambda) + ") is unreachable: " +
                               p.diagnosis->message);
    }
  }
  if (plan.status != PlanStatus::kSuccess) {
    plan.timings.push_back({"total", total.ms()});
    return plan;
  }

  Stopwatch t_graph;
  std::vector<std::vector<Eigen::VectorXd>> layers;
  for (const SupportPointResult& p : plan.points) {
    std::vector<Eigen::VectorXd> layer;
    for (const Configuration& c : p.ik.configurations) layer.push_back(c.q);
    layers.push_back(std::move(layer));
  }
  plan.graph = make_configuration_graph(cell.group.dof(), layers);
  plan.timings.push_back({"graph", t_graph.ms()});

  Stopwatch t_minpath;
  if (cell.start) plan.start_index = nearest(plan.points.front().ik.configurations, *cell.start);
  const EdgeMetric metric = make_edge_metric(cell.planner.metric, cell.planner.velocity_limits,
                                             cell.planner.energy_coefficients);
  plan.minpath = min_path(plan.graph, metric, plan.start_index);
  plan.timings.push_back({"minpath", t_minpath.ms()});
  if (!plan.minpath.found) {
    plan.status = PlanStatus::kNoSequence;
    plan.diagnosis.push_back("no configuration sequence connects the support points");
    plan.timings.push_back({"total", total.ms()});
    return plan;
  }

  // SOTOS on the candidates: the k best sequences of Γ_L (or MINPATH's alone) and
  // the pure configuration sequences (configuration j at every point), the paper's
  // comparison.
  Stopwatch t_timing;
  std::vector<std::pair<std::vector<int>, std::string>> seqs;
  if (cell.planner.selection == Selection::kTimed) {
    int rank = 1;
    for (RankedPath& p : k_best_paths(plan.graph, metric, plan.start_index, cell.planner.candidates)) {
      seqs.emplace_back(std::move(p.sequence), "k-best #" + std::to_string(rank++));
    }
  } else {
    seqs.emplace_back(plan.minpath.sequence, "minpath");
  }
  int min_layer = plan.graph.layer_size(0);
  for (int k = 0; k < plan.graph.num_layers(); ++k) min_layer = std::min(min_layer, plan.graph.layer_size(k));
  for (int j = 0; j < min_layer; ++j) {
    std::vector<int> pure(static_cast<std::size_t>(plan.graph.num_layers()), j);
    bool seen = false;
    for (const auto& s : seqs) seen |= s.first == pure;
    if (!seen) seqs.emplace_back(std::move(pure), "pure configuration " + std::to_string(j + 1));
  }
  std::vector<TimeScalingResult> timings;
  for (auto& [seq, kind] : seqs) {
    CandidateTiming c;
    c.sequence = seq;
    c.kind = kind;
    c.path_cost = path_cost(plan.graph, metric, seq);
    c.respects_start = !plan.start_index || seq.front() == *plan.start_index;
    timings.push_back(time_scale_sequence(cell, plan.graph, seq));
    c.time_scale_duration = timings.back().initial_time_scale.back();
    c.duration = timings.back().trajectory.duration();
    c.stretch_iterations = timings.back().stretch_iterations;
    plan.candidates.push_back(std::move(c));
  }
  // Proxy: MINPATH's sequence (the first); timed: the fastest that respects the start.
  int chosen = 0;
  if (cell.planner.selection == Selection::kTimed) {
    for (std::size_t i = 0; i < plan.candidates.size(); ++i) {
      const CandidateTiming& c = plan.candidates[i];
      if (c.respects_start && c.duration < plan.candidates[static_cast<std::size_t>(chosen)].duration) chosen = static_cast<int>(i);
    }
  }
  plan.chosen_candidate = chosen;
  const double T = plan.candidates[static_cast<std::size_t>(chosen)].duration;
  for (CandidateTiming& c : plan.candidates) c.gain = T > 0 ? (c.duration - T) / T : 0.0;
  plan.path.found = true;
  plan.path.sequence = plan.candidates[static_cast<std::size_t>(chosen)].sequence;
  plan.path.cost = plan.candidates[static_cast<std::size_t>(chosen)].path_cost;
  plan.timing = std::move(timings[static_cast<std::size_t>(chosen)]);
  for (const std::string& note : plan.timing->notes) plan.warnings.push_back(note);
  for (int a = 0; a < cell.group.dof(); ++a) {
    const double ratio = plan.timing->max_velocity[a] / cell.planner.velocity_limits[a];
    if (ratio > 1 + 1e-9) {
      std::ostringstream msg;
      msg << "the delivered trajectory exceeds v_max of " << cell.group.joint_names[static_cast<std::size_t>(a)]
          << " by " << 100 * (ratio - 1) << " %"
          << (cell.planner.timing.check_quintic ? "" : " (timing mode 'paper' checks only the cubic spline)");
      plan.warnings.push_back(msg.str());
    }
  }
  if (plan.timing->rescaled) {
    plan.warnings.push_back("SOTOS reached its iteration cap; a uniform rescale met the limits");
  }
  plan.timings.push_back({"time_scaling", t_timing.ms()});

  Stopwatch t_dyn;
  trajectory_dynamics(cell, *plan.timing, plan.samples, plan.dynamics);
  for (const TorqueExceedance& e : plan.dynamics.exceedances) {
    std::ostringstream msg;
    msg << "drive torque of " << cell.group.joint_names[static_cast<std::size_t>(e.joint)] << " reaches "
        << e.torque << " N·m at t = " << e.time << " s, above its effort limit " << e.limit << " N·m by "
        << 100.0 * (std::abs(e.torque) / e.limit - 1.0) << " %";
    plan.warnings.push_back(msg.str());
  }
  plan.timings.push_back({"dynamics", t_dyn.ms()});
  plan.timings.push_back({"total", total.ms()});
  return plan;
}

}  // namespace cellplan
