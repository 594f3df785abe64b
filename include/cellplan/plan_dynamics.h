// After the motion is planned: the drive torques along it (RNEA, equal to the Lagrange
// form (4.1)-(4.3)), the minimum clearance, and the warnings an engineer must read.
#pragma once

#include <string>
#include <vector>

#include "cellplan/cell.h"
#include "cellplan/feasibility.h"
#include "cellplan/motion_check.h"
#include "cellplan/plan.h"
#include "cellplan/planning_problem.h"
#include "cellplan/timing.h"

namespace cellplan {

/// Drive torques and power at the output samples, and their peaks on a denser grid
/// (peak_samples per support interval, plus the timing's grid points where s̈ switches).
void trajectory_dynamics(const PlanningProblem& problem, const TimingResult& timing, TrajectorySamples& samples,
                         DynamicsSummary& summary);

/// The closest approach along the planned motion: what the motion check measured, and
/// the exact distances at the support points' configurations.
void minimum_clearance(const Plan& plan, const MotionCheckResult& check, FeasibilityChecker& checker,
                       CollisionSummary& collision);

/// Warnings of a successful plan: the timing's notes, limits the delivered motion exceeds
/// (SOTOS's paper mode), what the cycle time does not account for, insertions, torques
/// above their limits.
std::vector<std::string> plan_warnings(const PlanningProblem& problem, const Plan& plan);

}  // namespace cellplan
