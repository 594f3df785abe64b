// Side by side in one run on the pick-around-obstacle task (cells/pick_around_obstacle.yaml):
//   cellplan   — pick/place poses only; OMPL proposes the curve, ELMO/MINPATH/SOTOS time it;
//   paper      — the paper's hand-designed 11-point curve in the same cell (paper_pick_place.yaml);
//   ompl_alone — RRTConnect from the pick to the place configuration, simplified, then
//                time-scaled directly with the same limits (SOTOS on its waypoints).
// Prints JSON: per variant the median, min and max of planning time and cycle time over
// the repetitions (repetition r plans with seed + r, so the medians are over r different
// OMPL proposals, each reproducible),
// and whether the delivered motions were collision-free.
//   build/bench/compare_pick_place [repetitions]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cellplan/elmo.h"
#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/json.h"
#include "cellplan/planner.h"
#include "cellplan/support_curve_proposal.h"
#include "cellplan/time_scaling.h"

using namespace cellplan;

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Json stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  Json o = Json::object();
  if (v.empty()) return o;
  o.set("median", v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]));
  o.set("min", v.front());
  o.set("max", v.back());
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
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 10;
  const Cell pick = load_cell(CELLPLAN_SOURCE_DIR "/cells/pick_around_obstacle.yaml");
  const Cell paper = load_cell(CELLPLAN_SOURCE_DIR "/cells/paper_pick_place.yaml");
  const CollisionScene scene(pick.robot, pick.group, pick.objects, collision_options(pick));
  CollisionChecker checker(scene);

  struct Variant {
    std::string name;
    std::vector<double> planning_ms, cycle_s;
    int failures = 0, colliding = 0;
  };
  Variant cellplan{"cellplan", {}, {}, 0, 0}, hand{"paper_curve", {}, {}, 0, 0}, alone{"ompl_alone", {}, {}, 0, 0};

  // The pick and place configurations for OMPL alone: configuration 1 at the pick (the
  // robot's start), any free configuration at the place.
  const auto ends = elmo(pick);
  const Eigen::VectorXd q_pick = ends.front().ik.configurations.front().q;
  std::vector<Eigen::VectorXd> q_place;
  for (const Configuration& c : ends.back().ik.configurations) {
    if (!checker.check_configuration(c.q).collision) q_place.push_back(c.q);
  }

  Cell pick_r = pick;  // the same task, its seed varied per repetition
  for (int r = 0; r < reps; ++r) {
    pick_r.planner.seed = pick.planner.seed + static_cast<std::uint64_t>(r);
    auto t0 = std::chrono::steady_clock::now();
    const Plan a = plan_task(pick_r, &checker);
    cellplan.planning_ms.push_back(ms_since(t0));
    if (a.status == PlanStatus::kSuccess) {
      cellplan.cycle_s.push_back(a.timing->trajectory.duration());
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

    t0 = std::chrono::steady_clock::now();
    const JointPathProposal p = propose_joint_path(pick_r, checker, {q_pick}, q_place, pick.planner.proposal, pick_r.planner.seed);
    if (p.solved) {
      const TimeScalingResult ts = time_scale(p.waypoints, pick.planner.velocity_limits, pick.planner.timing);
      alone.planning_ms.push_back(ms_since(t0));
      alone.cycle_s.push_back(ts.trajectory.duration());
      alone.colliding += collision_free(checker, ts.trajectory) ? 0 : 1;
    } else {
      alone.planning_ms.push_back(ms_since(t0));
      ++alone.failures;
    }
  }

  Json out = Json::object();
  out.set("task", "cells/pick_around_obstacle.yaml");
  out.set("repetitions", reps);
  Json variants = Json::array();
  for (const Variant* v : {&cellplan, &hand, &alone}) {
    Json o = Json::object();
    o.set("variant", v->name);
    o.set("planning_ms", stats(v->planning_ms));
    o.set("cycle_time_s", stats(v->cycle_s));
    o.set("failures", v->failures);
    o.set("colliding_trajectories", v->colliding);
    variants.push(o);
  }
  out.set("variants", variants);
  std::fputs(out.dump().c_str(), stdout);
  return 0;
}
