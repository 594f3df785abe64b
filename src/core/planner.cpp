#include "cellplan/planner.h"

#include <sstream>

#include "cellplan/resource_limits.h"

#include "cellplan/detail/cpu_clock.h"

#include <chrono>
#include <map>

#include "cellplan/candidates.h"
#include "cellplan/curve_deviation.h"
#include "cellplan/delivery_check.h"
#include "cellplan/diagnosis.h"
#include "cellplan/elmo.h"
#include "cellplan/feasible_graph.h"
#include "cellplan/insertion.h"
#include "cellplan/motion_check.h"
#include "cellplan/plan_dynamics.h"

namespace cellplan {

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kUnreachable: return "unreachable";
    case PlanStatus::kNoSequence: return "no_sequence";
    case PlanStatus::kLimitsExceeded: return "limits_exceeded";
    case PlanStatus::kTimeBudgetExceeded: return "time_budget_exceeded";
  }
  return "?";
}

namespace {

/// Wall-clock and CPU milliseconds per stage, summed over the rounds of insertion,
/// reported in a fixed order.
class StageClock {
 public:
  template <class F>
  auto time(const char* stage, F&& f) {
    struct Add {
      StageClock* clock;
      const char* stage;
      std::chrono::steady_clock::time_point t0;
      double cpu0;
      ~Add() {
        StageTiming& t = clock->stages_[stage];
        t.ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        t.cpu_ms += detail::process_cpu_ms() - cpu0;
      }
    } add{this, stage, std::chrono::steady_clock::now(), detail::process_cpu_ms()};
    return f();
  }
  StageTiming total() const {
    return {"total", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count(),
            detail::process_cpu_ms() - start_cpu_};
  }
  void report(std::vector<StageTiming>& out, std::initializer_list<const char*> stages) const {
    for (const char* s : stages) {
      const auto it = stages_.find(s);
      StageTiming t = it == stages_.end() ? StageTiming{} : it->second;
      t.stage = s;
      out.push_back(t);
    }
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double start_cpu_ = detail::process_cpu_ms();
  std::map<std::string, StageTiming> stages_;
};

}  // namespace

namespace {

MotionStops motion_stops(const std::vector<SupportPointResult>& points, const Cell* carrying) {
  MotionStops stops;
  stops.carrying = carrying;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const SupportPoint& p = points[k].point;
    if (p.action == GripperAction::kNone) continue;
    stops.index.push_back(static_cast<int>(k));
    stops.dwell.push_back(p.dwell);
    stops.action.push_back(p.action);
    stops.label.push_back(p.label);
  }
  return stops;
}

std::size_t max_configurations(const std::vector<SupportPointResult>& points) {
  std::size_t m = 0;
  for (const SupportPointResult& p : points) m = std::max(m, p.ik.configurations.size());
  return m;
}

/// Why Γ_L would be too large to build (its edge count is known before), if it is.
std::optional<std::string> graph_too_large(const std::vector<SupportPointResult>& points) {
  double edges = 0;
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    edges += static_cast<double>(points[k].ik.configurations.size()) * static_cast<double>(points[k + 1].ik.configurations.size());
  }
  if (edges <= kMaxGraphEdges) return std::nullopt;
  std::ostringstream msg;
  msg << "the graph of configuration sequences would have " << edges << " edges, more than the cap of " << kMaxGraphEdges
      << " (configurations per support point up to " << max_configurations(points)
      << "): narrow robot.joint_limits, sample task.free_axis more coarsely or give fewer support points";
  return msg.str();
}

/// The delivered plan's last stages: its drive torques, its warnings, its closest
/// approaches measured densely, and the delivery invariant.
void finish_delivered(const Cell& cell, Plan& plan, MotionCheckResult& motion, FeasibilityChecker* checker, StageClock& clock) {
  const PlannerOptions& opt = cell.planner;
  check_time_budget(opt, "dynamics");
  clock.time("dynamics", [&] { trajectory_dynamics(cell, *plan.timing, plan.samples, plan.dynamics); });
  plan.warnings = plan_warnings(cell, plan);
  clock.report(plan.timings, {"dynamics"});
  if (checker) {
    clock.time("clearance", [&] {
      // The final plan's closest approaches, each to within kApproachResolution: the
      // delivered motion checked once more, measuring its close pairs densely.
      if (opt.report_approaches) motion = check_delivered_motion(cell, plan.points, *plan.timing, checker, kApproachResolution);
      minimum_clearance(plan, motion, *checker, plan.collision);
    });
    clock.report(plan.timings, {"clearance"});
  }
  // The invariant of a delivered plan: finite numbers, every claimed limit met.
  if (std::vector<std::string> v = delivery_violations(cell, plan); !v.empty()) {
    plan.status = PlanStatus::kLimitsExceeded;
    plan.diagnosis = std::move(v);
  }
}

}  // namespace

Plan plan_cell(const Cell& cell, FeasibilityChecker* checker) {
  Plan plan;
  StageClock clock;
  const PlannerOptions& opt = cell.planner;
  const bool deviation_insertion = deviation_insertion_enabled(cell);
  plan.collision.checked = checker != nullptr;
  plan.collision.clearance = opt.collision.clearance;
  plan.collision.self_clearance = opt.collision.self_clearance;

  // ELMO and node feasibility.
  clock.time("elmo", [&] {
    plan.points = elmo(cell);
    plan.collision.node_checks += check_all_nodes(cell, plan.points, checker);
  });
  plan.diagnosis = unreachable_points(plan.points);
  if (!plan.diagnosis.empty()) {
    plan.status = PlanStatus::kUnreachable;
    clock.report(plan.timings, {"elmo"});
    plan.timings.push_back(clock.total());
    return plan;
  }

  const EdgeMetric metric = make_edge_metric(opt.metric, opt.velocity_limits, opt.energy_coefficients);
  auto insert = [&](int k) {
    clock.time("insertion", [&] {
      InsertedPoint ins = inserted_point(cell, plan.points, k, plan.insertions + 1, checker);
      ++plan.insertions;
      plan.collision.node_checks += ins.node_checks;
      plan.points.insert(plan.points.begin() + k + 1, std::move(ins.point));
    });
  };
  auto fail = [&](PlanStatus status, std::vector<std::string> why) {
    plan.status = status;
    plan.diagnosis.insert(plan.diagnosis.end(), why.begin(), why.end());
  };
  FeasibleGraph fg;
  MotionCheckResult motion;
  std::optional<Cell> carrying;  // the cell with task.part on the TCP
  if (cell.part) carrying = cell_with_part(cell);
  for (;;) {
    check_time_budget(opt, "insertion");
    // An inserted point can be unreachable: C itself leaves the workspace there.
    if (std::vector<std::string> u = unreachable_points(plan.points); !u.empty()) {
      fail(PlanStatus::kUnreachable, u);
      break;
    }
    // Γ_L's size is known before it is built: beyond the cap it is a diagnosis, not hours.
    if (std::optional<std::string> big = graph_too_large(plan.points)) {
      fail(PlanStatus::kNoSequence, {*big});
      break;
    }
    // Γ_L and MINPATH over its feasible subgraph.
    plan.collision.edge_checks += fg.edge_checks;  // of the previous round's graph
    fg = clock.time("graph", [&] { return make_feasible_graph(plan.points, cell.group.dof()); });
    plan.start_index = start_configuration(cell, plan.points.front());
    plan.minpath = clock.time("minpath", [&] { return feasible_min_path(fg, metric, plan.start_index, checker, opt.lazy_edges); });
    if (!plan.minpath.found) {
      // A stretch whose every motion collides: insert a point there.
      const int k = checker ? blocked_stretch(fg, *checker) : -1;
      if (deviation_insertion && k >= 0 && plan.insertions < opt.max_insertions) {
        insert(k);
        continue;
      }
      fail(PlanStatus::kNoSequence, no_sequence(plan.points, fg, checker));
      break;
    }
    // MINPATH's elementary motions that depart from C: insert points there.
    if (deviation_insertion) {
      const std::vector<int> far = deviating_stretches(
          cell, elementary_motion_deviations(cell, plan.points, fg.graph, plan.minpath.sequence));
      if (!far.empty()) {
        if (plan.insertions + static_cast<int>(far.size()) > opt.max_insertions) {
          fail(PlanStatus::kNoSequence, {deviation_budget_exhausted(plan, far.front(), opt.max_insertions)});
          break;
        }
        for (auto it = far.rbegin(); it != far.rend(); ++it) insert(*it);
        continue;
      }
    }
    // The timed selection, then the chosen sequence timed in full (stopping for the
    // gripper at the pick and the place).
    check_time_budget(opt, "time_scaling");
    const MotionStops stops = motion_stops(plan.points, carrying ? &*carrying : nullptr);
    const CandidateSelection sel = clock.time("time_scaling", [&] {
      return select_candidate(cell, fg, plan.minpath, plan.start_index, metric, checker, &stops);
    });
    plan.candidates = sel.candidates;
    plan.candidates_pruned = sel.pruned;
    plan.chosen_candidate = sel.chosen;
    if (sel.chosen < 0) {
      fail(PlanStatus::kNoSequence, {timing_failed(sel.timing_failures)});
      break;
    }
    const CandidateTiming& chosen = sel.candidates[static_cast<std::size_t>(sel.chosen)];
    plan.path = MinPathResult{true, chosen.sequence, chosen.path_cost};
    plan.timing = clock.time("time_scaling", [&] { return time_sequence(cell, fg.graph, chosen.sequence, TimingDetail::kFull, &stops); });
    if (!plan.timing->ok) {
      fail(PlanStatus::kNoSequence, {timing_failed({plan.timing->message})});
      break;
    }
    // The delivered motion: its deviation from C and its collisions.
    plan.deviation = elementary_motion_deviations(cell, plan.points, fg.graph, plan.path.sequence);
    motion = clock.time("trajectory_check", [&] { return check_delivered_motion(cell, plan.points, *plan.timing, checker); });
    plan.collision.path_checks += motion.collision_checks;
    plan.trajectory_deviation = motion.deviation;
    if (motion.failed_stretch >= 0) {
      if (plan.insertions < opt.max_insertions && (deviation_insertion || checker)) {
        insert(motion.failed_stretch);
        continue;
      }
      fail(PlanStatus::kNoSequence, {motion_check_failed(plan, motion.failed_stretch, describe_failure(motion))});
      break;
    }
    break;
  }
  plan.collision.edge_checks += fg.edge_checks;
  plan.graph = fg.graph;
  plan.edge_state = fg.edge_state;
  plan.collision.edges_in_graph = static_cast<long long>(fg.mask.num_edges());
  plan.collision.infeasible_nodes = fg.infeasible_nodes;
  plan.collision.blocked_edges = fg.blocked;
  clock.report(plan.timings, {"elmo", "insertion", "graph", "minpath", "time_scaling", "trajectory_check"});
  if (plan.status != PlanStatus::kSuccess) {
    plan.path = MinPathResult{};
    plan.timing.reset();
    plan.timings.push_back(clock.total());
    return plan;
  }

  finish_delivered(cell, plan, motion, checker, clock);
  plan.timings.push_back(clock.total());
  return plan;
}

}  // namespace cellplan
