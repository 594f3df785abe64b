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

namespace {

void record_cover(const CoverSummary& cover, CollisionSummary& collision) {
  collision.geometry = "hulls";
  collision.hull_meshes = cover.meshes;
  collision.hulls = cover.hulls;
  collision.hull_triangles = cover.triangles;
  collision.max_hull_excess = cover.max_excess;
  collision.hulls_cached = cover.cached;
}

}  // namespace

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
    if (!cell.planner.collision_checking || !has_collision_geometry(cell)) return plan_task(problem, nullptr);
    const CollisionScene scene(cell);
    CollisionChecker checker(scene);
    Plan plan = plan_task(problem, &checker);
    plan.collision.distance_queries = checker.distance_queries();
    const CoverSummary cover = scene.cover_summary();
    if (cover.meshes == 0) return plan;
    if (plan.status == PlanStatus::kSuccess || plan.status == PlanStatus::kTimeBudgetExceeded) {
      record_cover(cover, plan.collision);
      return plan;
    }
    // The hulls exceed their meshes: where they left no way, the meshes may. The task
    // planned again on the meshes alone gives the answer a plan on them would.
    CollisionOptions exact = cell.planner.collision;
    exact.geometry = CollisionGeometry::kMesh;
    problem.planner.collision.geometry = CollisionGeometry::kMesh;
    const CollisionScene mesh_scene(cell, exact);
    CollisionChecker mesh_checker(mesh_scene);
    Plan on_meshes = plan_task(problem, &mesh_checker);
    on_meshes.collision.distance_queries = checker.distance_queries() + mesh_checker.distance_queries();
    on_meshes.collision.geometry_note = std::string("the search on hulls ended ") + to_string(plan.status) +
                                        "; planned again on the meshes";
    return on_meshes;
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
