// Automatic insertion of support points (what the paper's engineer did by hand for P3,
// P5, P6, P7 and P9): a new point of C at the λ midpoint between two neighbours, where
// the motion departs from C or collides.
#pragma once

#include "cellplan/cell.h"
#include "cellplan/feasibility.h"
#include "cellplan/plan.h"

namespace cellplan {

/// True when the cell asks for insertion on deviation (a finite max_deviation or
/// max_orientation_deviation).
bool deviation_insertion_enabled(const Cell& cell);

/// Inserts the midpoint of C between plan.points[k] and plan.points[k+1] (labelled
/// I1, I2, ... in order of insertion), solved by ELMO with continuation from both
/// neighbours and node-checked; counts it in plan.insertions.
void insert_support_point(const Cell& cell, Plan& plan, int k, FeasibilityChecker* checker);

}  // namespace cellplan
