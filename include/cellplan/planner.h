// The pipeline of a cell: ELMO at every support point, node feasibility, MINPATH over
// the feasible Γ_L, insertion where the motion departs from C or collides, the timed
// selection of a sequence, the check of the delivered motion, and the drive torques.
// Plain data in (a PlanningProblem over a loaded Cell), plain data out (Plan); the CLI and the outputs only read a Plan.
// Each stage lives in its own file (elmo.h, feasible_graph.h, insertion.h,
// candidates.h, timing.h, motion_check.h, diagnosis.h, plan_dynamics.h).
#pragma once

#include "cellplan/cell.h"
#include "cellplan/feasibility.h"
#include "cellplan/plan.h"
#include "cellplan/planning_problem.h"

namespace cellplan {

/// Plans the problem: its support points from its start with its options, over its
/// cell's model and scene. Without a checker nothing is collision-checked. Unreachable
/// points, missing sequences and limits that allow no motion are ordinary outcomes
/// (status and diagnosis), not exceptions.
Plan plan_cell(const PlanningProblem& problem, FeasibilityChecker* checker = nullptr);

/// Plans the cell as loaded (plan_cell of PlanningProblem(cell)).
Plan plan_cell(const Cell& cell, FeasibilityChecker* checker = nullptr);

}  // namespace cellplan
