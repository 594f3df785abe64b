// The pipeline of a cell: ELMO at every support point, node feasibility, MINPATH over
// the feasible Γ_L, insertion where the motion departs from C or collides, the timed
// selection of a sequence, the check of the delivered motion, and the drive torques.
// Plain data in (Cell), plain data out (Plan); the CLI and the outputs only read a Plan.
// Each stage lives in its own file (elmo.h, feasible_graph.h, insertion.h,
// candidates.h, timing.h, motion_check.h, diagnosis.h, plan_dynamics.h).
#pragma once

#include "cellplan/cell.h"
#include "cellplan/feasibility.h"
#include "cellplan/plan.h"

namespace cellplan {

/// Plans the cell. Without a checker nothing is collision-checked. Unreachable points,
/// missing sequences and limits that allow no motion are ordinary outcomes (status and
/// diagnosis), not exceptions.
Plan plan_cell(const Cell& cell, FeasibilityChecker* checker = nullptr);

}  // namespace cellplan
