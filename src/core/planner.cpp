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

MotionStops motion_stops(const std::vector<SupportPointResult>& points, const RobotModel* carrying) {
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
void finish_delivered(const PlanningProblem& problem, Plan& plan, MotionCheckResult& motion, FeasibilityChecker* checker,
                      StageClock& clock) {
  const PlannerOptions& opt = problem.planner;
  check_time_budget(opt, "dynamics");
  clock.time("dynamics", [&] { trajectory_dynamics(problem, *plan.timing, plan.samples, plan.dynamics); });
  plan.warnings = plan_warnings(problem, plan);
  clock.report(plan.timings, {"dynamics"});
  if (checker) {
    // The verdict is measured on the exact geometry, whatever the search measured on.
    FeasibilityChecker& exact = checker->verifier();
    const bool other_geometry = &exact != checker;
    clock.time("clearance", [&] {
      // The final plan's closest approaches, each to within kApproachResolution: the
      // delivered motion checked once more, measuring its close pairs densely.
      // Not for a run inside the pick and place, whose clearances are not reported (the
      // assembled plan's are): on vendors' meshes this was a third of its time.
      if (!opt.report_approaches) return;
      motion = check_delivered_motion(problem, plan.points, *plan.timing, &exact, kApproachResolution);
      minimum_clearance(plan, motion, exact, plan.collision);
    });
    clock.report(plan.timings, {"clearance"});
    if (other_geometry && opt.report_approaches && motion.failed_stretch >= 0) {
      // A cover contains its mesh, so only a motion not proven free (the advancement's cap)
      // can fail here: said, not delivered.
      plan.status = PlanStatus::kNoSequence;
      plan.diagnosis = {motion_check_failed(plan.points, motion.failed_stretch, "on the exact meshes: " + describe_failure(motion))};
      plan.timing.reset();
      plan.path = {};
      return;
    }
  }
  // The invariant of a delivered plan: finite numbers, every claimed limit met.
  if (std::vector<std::string> v = delivery_violations(problem, plan); !v.empty()) {
    plan.status = PlanStatus::kLimitsExceeded;
    plan.diagnosis = std::move(v);
  }
}

}  // namespace

Plan plan_cell(const Cell& cell, FeasibilityChecker* checker) { return plan_cell(PlanningProblem(cell), checker); }

namespace {

/// What plan_cell works on through its rounds of insertion, seen by no one else: the
/// points so far, the last graph, the chosen sequence and its timing, the counters. The
/// Plan is assembled from it once, when the rounds are done (assemble_plan).
struct PlanningState {
  std::vector<SupportPointResult> points;
  FeasibleGraph fg;
  std::optional<int> start_index;
  MinPathResult minpath, path;
  CandidateSelection selection;
  std::optional<TimingResult> timing;
  std::vector<DeviationReport> deviation;
  MotionCheckResult motion;
  int insertions = 0;
  long long node_checks = 0, edge_checks = 0, path_checks = 0;
  PlanStatus status = PlanStatus::kSuccess;
  std::vector<std::string> diagnosis;

  void fail(PlanStatus s, std::vector<std::string> why) {
    status = s;
    diagnosis.insert(diagnosis.end(), why.begin(), why.end());
  }
};

/// The rounds of plan_cell: each builds Γ_L over the points so far, runs MINPATH, the
/// timed selection and the motion check, and either ends (planned, or failed with its
/// diagnosis) or inserts support points where the motion departs from C or collides and
/// asks for another round.
class PlanRounds {
 public:
  PlanRounds(const PlanningProblem& problem, FeasibilityChecker* checker, StageClock& clock, PlanningState& state)
      : problem_(problem), opt_(problem.planner), checker_(checker), clock_(clock), st_(state),
        metric_(make_edge_metric(opt_.metric, opt_.velocity_limits, opt_.energy_coefficients)),
        deviation_insertion_(deviation_insertion_enabled(opt_)) {
    if (problem.cell.part) carrying_ = robot_with_part(problem.cell);
  }

  /// Runs the rounds until one ends.
  void run() {
    while (round()) {
    }
  }

 private:
  /// One round; true: a point was inserted, plan again.
  bool round() {
    check_time_budget(opt_, "insertion");
    // An inserted point can be unreachable: C itself leaves the workspace there.
    if (std::vector<std::string> u = unreachable_points(st_.points); !u.empty()) return fail(PlanStatus::kUnreachable, u);
    // Γ_L's size is known before it is built: beyond the cap it is a diagnosis, not hours.
    if (std::optional<std::string> big = graph_too_large(st_.points)) return fail(PlanStatus::kNoSequence, {*big});
    // Γ_L and MINPATH over its feasible subgraph.
    st_.edge_checks += st_.fg.edge_checks;  // of the previous round's graph
    st_.fg = clock_.time("graph", [&] { return make_feasible_graph(st_.points, problem_.cell.group.dof()); });
    st_.start_index = start_configuration(problem_.start, st_.points.front());
    st_.minpath = clock_.time("minpath", [&] {
      return feasible_min_path(st_.fg, metric_, st_.start_index, checker_, opt_.lazy_edges);
    });
    if (!st_.minpath.found) {
      // A stretch whose every motion collides: insert a point there.
      const int k = checker_ ? blocked_stretch(st_.fg, *checker_) : -1;
      if (deviation_insertion_ && k >= 0 && st_.insertions < opt_.max_insertions) return insert({k});
      return fail(PlanStatus::kNoSequence, no_sequence(st_.points, st_.fg, checker_));
    }
    // MINPATH's elementary motions that depart from C: insert points there.
    if (deviation_insertion_) {
      const std::vector<int> far = deviating_stretches(
          opt_, elementary_motion_deviations(problem_.cell, st_.points, st_.fg.graph, st_.minpath.sequence));
      if (!far.empty()) {
        if (st_.insertions + static_cast<int>(far.size()) > opt_.max_insertions) {
          return fail(PlanStatus::kNoSequence,
                      {deviation_budget_exhausted(st_.points, st_.insertions, far.front(), opt_.max_insertions)});
        }
        return insert(far);
      }
    }
    if (!timed_selection()) return false;
    // The delivered motion: its deviation from C and its collisions.
    st_.deviation = elementary_motion_deviations(problem_.cell, st_.points, st_.fg.graph, st_.path.sequence);
    st_.motion = clock_.time("trajectory_check", [&] { return check_delivered_motion(problem_, st_.points, *st_.timing, checker_); });
    st_.path_checks += st_.motion.collision_checks;
    if (st_.motion.failed_stretch < 0) return false;  // planned
    if (st_.insertions < opt_.max_insertions && (deviation_insertion_ || checker_)) return insert({st_.motion.failed_stretch});
    return fail(PlanStatus::kNoSequence,
                {motion_check_failed(st_.points, st_.motion.failed_stretch, describe_failure(st_.motion))});
  }

  /// The timed selection, then the chosen sequence timed in full (stopping for the
  /// gripper at the pick and the place). False: nothing could be timed (the state failed).
  bool timed_selection() {
    check_time_budget(opt_, "time_scaling");
    const MotionStops stops = motion_stops(st_.points, carrying_ ? &*carrying_ : nullptr);
    st_.selection = clock_.time("time_scaling", [&] {
      return select_candidate(problem_, st_.fg, st_.minpath, st_.start_index, metric_, checker_, &stops);
    });
    if (st_.selection.chosen < 0) return fail(PlanStatus::kNoSequence, {timing_failed(st_.selection.timing_failures)});
    const CandidateTiming& chosen = st_.selection.candidates[static_cast<std::size_t>(st_.selection.chosen)];
    st_.path = MinPathResult{true, chosen.sequence, chosen.path_cost};
    st_.timing = clock_.time("time_scaling", [&] {
      return time_sequence(problem_, st_.fg.graph, chosen.sequence, TimingDetail::kFull, &stops);
    });
    if (!st_.timing->ok) return fail(PlanStatus::kNoSequence, {timing_failed({st_.timing->message})});
    return true;
  }

  /// New points after each of the stretches `after` (increasing), numbered in the
  /// order of C.
  bool insert(const std::vector<int>& after) {
    for (auto it = after.rbegin(); it != after.rend(); ++it) {
      clock_.time("insertion", [&] {
        InsertedPoint ins = inserted_point(problem_, st_.points, *it, st_.insertions + 1, checker_);
        ++st_.insertions;
        st_.node_checks += ins.node_checks;
        st_.points.insert(st_.points.begin() + *it + 1, std::move(ins.point));
      });
    }
    return true;
  }

  bool fail(PlanStatus status, std::vector<std::string> why) {
    st_.fail(status, std::move(why));
    return false;
  }

  const PlanningProblem& problem_;
  const PlannerOptions& opt_;
  FeasibilityChecker* checker_;
  StageClock& clock_;
  PlanningState& st_;
  const EdgeMetric metric_;
  const bool deviation_insertion_;
  std::optional<RobotModel> carrying_;  // the robot with task.part on the TCP
};

/// The Plan of the finished rounds (the state moved over); a failed plan has no path and
/// no timing.
Plan assemble_plan(const PlanningProblem& problem, PlanningState&& st, FeasibilityChecker* checker) {
  Plan plan;
  plan.status = st.status;
  plan.diagnosis = std::move(st.diagnosis);
  plan.collision.checked = checker != nullptr;
  plan.collision.clearance = problem.planner.collision.clearance;
  plan.collision.self_clearance = problem.planner.collision.self_clearance;
  plan.collision.node_checks = st.node_checks;
  plan.collision.edge_checks = st.edge_checks + st.fg.edge_checks;
  plan.collision.path_checks = st.path_checks;
  plan.collision.edges_in_graph = static_cast<long long>(st.fg.mask.num_edges());
  plan.collision.infeasible_nodes = st.fg.infeasible_nodes;
  plan.collision.blocked_edges = std::move(st.fg.blocked);
  plan.points = std::move(st.points);
  plan.graph = std::move(st.fg.graph);
  plan.edge_state = std::move(st.fg.edge_state);
  plan.start_index = st.start_index;
  plan.minpath = std::move(st.minpath);
  plan.candidates = std::move(st.selection.candidates);
  plan.candidates_pruned = st.selection.pruned;
  plan.chosen_candidate = st.selection.chosen;
  plan.deviation = std::move(st.deviation);
  plan.trajectory_deviation = st.motion.deviation;
  plan.insertions = st.insertions;
  if (plan.status == PlanStatus::kSuccess) {
    plan.path = std::move(st.path);
    plan.timing = std::move(st.timing);
  }
  return plan;
}

}  // namespace

Plan plan_cell(const PlanningProblem& problem, FeasibilityChecker* checker) {
  StageClock clock;
  PlanningState state;
  // ELMO and node feasibility.
  clock.time("elmo", [&] {
    state.points = elmo(problem);
    state.node_checks += check_all_nodes(problem, state.points, checker);
  });
  state.diagnosis = unreachable_points(state.points);
  if (!state.diagnosis.empty()) {
    state.status = PlanStatus::kUnreachable;
    Plan plan = assemble_plan(problem, std::move(state), checker);
    clock.report(plan.timings, {"elmo"});
    plan.timings.push_back(clock.total());
    return plan;
  }
  PlanRounds(problem, checker, clock, state).run();
  MotionCheckResult motion = state.motion;
  Plan plan = assemble_plan(problem, std::move(state), checker);
  clock.report(plan.timings, {"elmo", "insertion", "graph", "minpath", "time_scaling", "trajectory_check"});
  if (plan.status == PlanStatus::kSuccess) finish_delivered(problem, plan, motion, checker, clock);
  plan.timings.push_back(clock.total());
  return plan;
}

}  // namespace cellplan
