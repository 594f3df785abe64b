#include "cellplan/planner.h"

#include <chrono>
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
  plan.path = min_path(plan.graph, metric, plan.start_index);
  plan.timings.push_back({"minpath", t_minpath.ms()});
  if (!plan.path.found) {
    plan.status = PlanStatus::kNoSequence;
    plan.diagnosis.push_back("no configuration sequence connects the support points");
  }
  plan.timings.push_back({"total", total.ms()});
  return plan;
}

}  // namespace cellplan
