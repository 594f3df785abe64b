// The whole job for a loaded cell, as `cellplan plan` and `cellplan check` run it:
// collision-checked whenever the robot or the cell has geometry (unless the cell turns
// checking off), pick-and-place stretches and blocked point curves given OMPL detours.
// The one entry point for callers that hold only a Cell: the sweep, the Python module,
// a program built against the installed package.
#pragma once

#include <cstdint>
#include <optional>

#include "cellplan/feasibility.h"
#include "cellplan/planner.h"

namespace cellplan {

/// What a caller overrides in a loaded cell for one plan: the CLI's --seed and --metric,
/// the Python module's plan(cell, seed=, metric=). Unset: the cell's own.
struct PlanOverrides {
  std::optional<std::uint64_t> seed;  ///< planner.seed
  std::optional<Metric> metric;       ///< planner.metric
  bool empty() const { return !seed && !metric; }
};

/// The cell as the overrides say (the one place where they are applied).
void apply_overrides(Cell& cell, const PlanOverrides& overrides);

/// The pick-and-place flow (src/pipeline/pick_and_place.cpp): each stretch between given poses
/// is first planned along its straight curve; where that is infeasible OMPL proposes
/// a curve; then the assembled curve is planned. Point-list tasks are planned as
/// plan_cell does; when no collision-free sequence follows the given curve, its
/// blocked stretches get proposals the same way (the given points are kept).
/// `plan.stretches` records what happened per stretch.
Plan plan_task(const PlanningProblem& problem, FeasibilityChecker* checker);

/// plan_task of the cell as loaded.
Plan plan_task(const Cell& cell, FeasibilityChecker* checker);

/// Whether the robot's links or the cell's objects have collision geometry.
bool has_collision_geometry(const Cell& cell);

/// Plans the cell with its own collision scene (plan_task; plan.collision filled in).
Plan plan_with_checks(const Cell& cell);

}  // namespace cellplan
