#include "cellplan/pipeline.h"

#include <optional>

#include "cellplan/collision_scene.h"
#include "cellplan/support_curve_proposal.h"

namespace cellplan {

bool has_collision_geometry(const Cell& cell) {
  bool geometry = !cell.objects.empty();
  for (const Link& l : cell.robot.links) geometry |= !l.collision.empty();
  return geometry;
}

Plan plan_with_checks(const Cell& cell) {
  std::optional<CollisionScene> scene;
  std::optional<CollisionChecker> checker;
  if (cell.planner.collision_checking && has_collision_geometry(cell)) {
    scene.emplace(cell);
    checker.emplace(*scene);
  }
  Plan plan = plan_task(cell, checker ? &*checker : nullptr);
  if (checker) plan.collision.distance_queries = checker->distance_queries();
  return plan;
}

}  // namespace cellplan
