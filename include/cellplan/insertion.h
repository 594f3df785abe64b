// Automatic insertion of support points (what the paper's engineer did by hand for P3,
// P5, P6, P7 and P9): a new point of C at the λ midpoint between two neighbours, where
// the motion departs from C or collides.
#pragma once

#include "cellplan/cell.h"
#include "cellplan/feasibility.h"
#include "cellplan/plan.h"
#include "cellplan/planning_problem.h"

namespace cellplan {

/// True when the options ask for insertion on deviation (a finite max_deviation or
/// max_orientation_deviation).
bool deviation_insertion_enabled(const PlannerOptions& options);

/// The insertion stage's result: the new support point and the node checks it took.
struct InsertedPoint {
  SupportPointResult point;
  long long node_checks = 0;
};

/// The midpoint of C between points[k] and points[k+1], the `number`-th insertion of the
/// plan (labelled I<number>, its random stream seed_stream::inserted_point(number)),
/// solved by ELMO with continuation from both neighbours' configurations and
/// node-checked. The caller places it after points[k].
InsertedPoint inserted_point(const PlanningProblem& problem, const std::vector<SupportPointResult>& points, int k,
                             int number, FeasibilityChecker* checker);

}  // namespace cellplan
