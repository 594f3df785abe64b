// Side by side in one run on the pick-around-obstacle task (cells/pick_around_obstacle.yaml),
// every variant with the same limits (the cell's v_max = 1 rad/s and a_max = 2 rad/s²):
//   cellplan     — pick/place poses only; OMPL proposes the curve, ELMO/MINPATH/insertion
//                  and the time-optimal timing make the motion (plan_task, as the CLI);
//   paper_curve  — the paper's hand-designed 11-point curve in the same cell;
//   ompl_alone   — what a user of OMPL alone does with the same task: the same four poses
//                  (pick, retreat, approach, place), their IK inside the planning time,
//                  RRTConnect (same settings) from the retreat configuration to every free
//                  approach configuration, OMPL's simplifier, straight retreat and approach
//                  segments; its path timed two ways:
//       _straight — segment by segment, at rest at every waypoint, each segment straight
//                   in joint space: exactly the path OMPL checked (v and a limits);
//       _smooth   — one time-optimal motion through the waypoints (cellplan's timing,
//                   v and a), whose spline may leave the checked path: checked densely and
//                   counted.
// Repetition r uses seed 1 + r for cellplan and for OMPL alone alike. Prints JSON: per
// variant median/min/max of planning time and cycle time, failures, colliding motions,
// and per seed the ratio of cellplan's cycle time to OMPL alone's.
//   build/bench/compare_pick_place [repetitions (default 30)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <tuple>
#include <string>
#include <vector>

#include "cellplan/elmo.h"
#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/json.h"
#include "cellplan/planner.h"
#include "cellplan/pipeline.h"
#include "cellplan/support_curve_proposal.h"
#include "cellplan/time_scaling.h"
#include "cellplan/timing.h"

using namespace cellplan;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Json stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Json o = Json::object();
  if (v.empty()) return o;
  o["median"] = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  o["min"] = v.front();
  o["max"] = v.back();
  return o;
}

/// Dense check of a timed trajectory against the scene.
bool collision_free(CollisionChecker& checker, const Trajectory& tr) {
  Eigen::VectorXd q, qd, qdd;
  for (int i = 0; i <= 2000; ++i) {
    tr.evaluate(tr.duration() * i / 2000, q, qd, qdd);
    if (checker.check_configuration(q).collision) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 30;
  const Cell pick = load_cell(CELLPLAN_SOURCE_DIR "/cells/pick_around_obstacle.yaml");
  Cell paper = load_cell(CELLPLAN_SOURCE_DIR "/cells/paper_pick_place.yaml");
  // The paper's curve with the same limits and timing as the others (its cell keeps
  // SOTOS and no acceleration limit to reproduce the paper's figures).
  paper.planner.timing = pick.planner.timing;
  const CollisionScene scene(pick);
  CollisionChecker checker(scene);

  struct Variant {
    std::string name;
    std::vector<double> planning_ms, cycle_s;
    int failures = 0, colliding = 0;
  };
  Variant cellplan{"cellplan", {}, {}, 0, 0}, hand{"paper_curve", {}, {}, 0, 0};
  Variant straight{"ompl_alone_straight", {}, {}, 0, 0}, smooth{"ompl_alone_smooth", {}, {}, 0, 0};
  std::vector<double> ratio_straight, ratio_smooth;

  // The nearest configuration of a set to q (joint distance), or none.
  auto nearest = [](const std::vector<Eigen::VectorXd>& set, const Eigen::VectorXd& q) {
    std::optional<Eigen::VectorXd> best;
    for (const Eigen::VectorXd& c : set) {
      if (!best || (c - q).norm() < (*best - q).norm()) best = c;
    }
    return best;
  };

  Cell pick_r = pick;  // the same task, its seed varied per repetition
  for (int r = 0; r < reps; ++r) {
    pick_r.planner.seed = pick.planner.seed + static_cast<std::uint64_t>(r);
    auto t0 = std::chrono::steady_clock::now();
    const Plan a = plan_task(pick_r, &checker);
    cellplan.planning_ms.push_back(ms_since(t0));
    double ours = NAN;
    if (a.status == PlanStatus::kSuccess) {
      ours = a.timing->trajectory.duration();
      cellplan.cycle_s.push_back(ours);
      cellplan.colliding += collision_free(checker, a.timing->trajectory) ? 0 : 1;
    } else {
      ++cellplan.failures;
    }

    t0 = std::chrono::steady_clock::now();
    const Plan b = plan_cell(paper, &checker);
    hand.planning_ms.push_back(ms_since(t0));
    if (b.status == PlanStatus::kSuccess) {
      hand.cycle_s.push_back(b.timing->trajectory.duration());
      hand.colliding += collision_free(checker, b.timing->trajectory) ? 0 : 1;
    } else {
      ++hand.failures;
    }

    // OMPL alone: IK of the four poses (seeded like cellplan's), the configurations a user
    // would take, RRTConnect between retreat and approach, straight ends.
    t0 = std::chrono::steady_clock::now();
    const std::vector<SupportPointResult> ik = elmo(PlanningProblem(pick_r));  // pick, retreat, approach, place
    auto free_configurations = [&](const SupportPointResult& p) {
      std::vector<Eigen::VectorXd> out;
      for (const Configuration& c : p.ik.configurations) {
        if (!checker.check_configuration(c.q).collision) out.push_back(c.q);
      }
      return out;
    };
    const auto q_pick = nearest(free_configurations(ik.front()), *pick.start);
    const auto q_retreat = q_pick ? nearest(free_configurations(ik[1]), *q_pick) : std::nullopt;
    const std::vector<Eigen::VectorXd> approach = free_configurations(ik[2]);
    std::optional<JointPathProposal> p;
    ProposalOptions plain = pick.planner.proposal;  // OMPL's own simplifier, as a user of OMPL alone has it
    plain.timed_shortcuts = 0;
    if (q_retreat && !approach.empty()) p = propose_joint_path(pick_r, checker, {*q_retreat}, approach, plain, pick_r.planner.seed);
    std::vector<Eigen::VectorXd> path;
    if (p && p->solved) {
      const auto q_place = nearest(free_configurations(ik.back()), p->waypoints.back());
      if (q_place) {
        path.push_back(*q_pick);
        for (const Eigen::VectorXd& w : p->waypoints) path.push_back(w);
        path.push_back(*q_place);
      }
    }
    const double planning = ms_since(t0);
    if (path.empty()) {
      for (Variant* v : {&straight, &smooth}) v->planning_ms.push_back(planning), ++v->failures;
      continue;
    }
    MotionStops stops;  // at rest at every waypoint: straight segments
    for (std::size_t i = 0; i < path.size(); ++i) {
      stops.index.push_back(static_cast<int>(i));
      stops.dwell.push_back(0.0);
      stops.action.push_back(GripperAction::kNone);
      stops.label.push_back("w" + std::to_string(i));
    }
    t0 = std::chrono::steady_clock::now();
    const TimingResult ts = time_configurations(PlanningProblem(pick_r), path, TimingDetail::kFull, &stops);
    straight.planning_ms.push_back(planning + ms_since(t0));
    t0 = std::chrono::steady_clock::now();
    const TimingResult tm = time_configurations(PlanningProblem(pick_r), path, TimingDetail::kFull);
    smooth.planning_ms.push_back(planning + ms_since(t0));
    for (auto [v, t, ratio] : {std::tuple{&straight, &ts, &ratio_straight}, std::tuple{&smooth, &tm, &ratio_smooth}}) {
      if (!t->ok) {
        ++v->failures;
        continue;
      }
      v->cycle_s.push_back(t->trajectory.duration());
      v->colliding += collision_free(checker, t->trajectory) ? 0 : 1;
      if (std::isfinite(ours)) ratio->push_back(ours / t->trajectory.duration());
    }
  }

  Json out = Json::object();
  out["task"] = "cells/pick_around_obstacle.yaml";
  out["limits"] = "v_max 1 rad/s, a_max 2 rad/s^2 for every variant";
  out["repetitions"] = reps;
  Json variants = Json::array();
  for (const Variant* v : {&cellplan, &hand, &straight, &smooth}) {
    Json o = Json::object();
    o["variant"] = v->name;
    o["planning_ms"] = stats(v->planning_ms);
    o["cycle_time_s"] = stats(v->cycle_s);
    if (!v->cycle_s.empty()) {
      o["cycle_time_spread"] = *std::max_element(v->cycle_s.begin(), v->cycle_s.end()) /
                                     *std::min_element(v->cycle_s.begin(), v->cycle_s.end());
    }
    o["failures"] = v->failures;
    o["colliding_trajectories"] = v->colliding;
    variants.push_back(o);
  }
  out["variants"] = variants;
  out["cellplan_over_ompl_alone_straight_per_seed"] = stats(ratio_straight);
  out["cellplan_over_ompl_alone_smooth_per_seed"] = stats(ratio_smooth);
  std::fputs(cellplan::dump_json(out).c_str(), stdout);
  return 0;
}
