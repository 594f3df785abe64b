#include "cellplan/pipeline.h"

#include <chrono>
#include <cmath>
#include <optional>

#include "cellplan/collision_scene.h"
#include "cellplan/json.h"
#include "cellplan/support_curve_proposal.h"

namespace cellplan {

bool has_collision_geometry(const Cell& cell) {
  bool geometry = !cell.objects.empty();
  for (const Link& l : cell.robot.links) geometry |= !l.collision.empty();
  return geometry;
}

void apply_overrides(Cell& cell, const PlanOverrides& overrides) {
  if (overrides.seed) cell.planner.seed = *overrides.seed;
  if (overrides.metric) cell.planner.metric = *overrides.metric;
}

Plan plan_with_checks(const Cell& cell) {
  const auto start = std::chrono::steady_clock::now();
  // planner.time_budget from here on: every stage of this run sees the deadline.
  PlanningProblem problem(cell);
  problem.planner.deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                         std::chrono::duration<double>(cell.planner.time_budget));
  try {
    std::optional<CollisionScene> scene;
    std::optional<CollisionChecker> checker;
    if (cell.planner.collision_checking && has_collision_geometry(cell)) {
      scene.emplace(cell);
      checker.emplace(*scene);
    }
    Plan plan = plan_task(problem, checker ? &*checker : nullptr);
    if (checker) plan.collision.distance_queries = checker->distance_queries();
    return plan;
  } catch (const TimeBudgetExceeded& e) {
    // An ordinary outcome: the outputs of a failed plan, the diagnosis naming the budget.
    Plan plan;
    plan.status = PlanStatus::kTimeBudgetExceeded;
    plan.diagnosis.push_back("not planned within " + format_number(cell.planner.time_budget) +
                             " s (planner.time_budget): stopped in the stage '" + e.what() + "' after " +
                             format_number(std::round(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() * 10) / 10) +
                             " s; raise planner.time_budget or make the task smaller");
    return plan;
  }
}

}  // namespace cellplan
