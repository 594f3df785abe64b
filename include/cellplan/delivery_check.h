// The invariant of a delivered plan: every number finite, and the motion within every
// limit it claims — joint positions, velocities, accelerations, jerks and drive moments —
// checked on the delivered trajectory itself (exact polynomial extrema; drive moments at
// the samples). A plan that breaks it is not delivered: exit 1 with the reason.
#pragma once

#include <string>
#include <vector>

#include "cellplan/cell.h"
#include "cellplan/plan.h"
#include "cellplan/planning_problem.h"

namespace cellplan {

/// The reasons the plan's motion cannot be delivered; empty when it can.
std::vector<std::string> delivery_violations(const PlanningProblem& problem, const Plan& plan);

}  // namespace cellplan
