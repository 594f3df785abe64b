// What the hand holds at a support point and on the motion between two: the carried
// part is attached from the pick to the place (SupportPoint::carrying). At the pick and
// the place themselves it rests on its support, so the configuration there is checked
// without it; the motions leaving the pick and reaching the place may let it touch the
// objects it touches at those ends (the tray it is lifted out of, the fixture it is set
// into), as MoveIt allows the support surface during a retreat or an approach.
#pragma once

#include <Eigen/Core>

#include "cellplan/feasibility.h"
#include "cellplan/support_points.h"

namespace cellplan {

/// For the configurations of one support point.
Holding node_holding(const SupportPoint& p);

/// Adds the objects the part touches at q (its support there) to what it may touch.
void allow_support(FeasibilityChecker& checker, const Eigen::VectorXd& q, Holding& holding);

/// For the motion from a (at qa) to the next point b (at qb).
Holding motion_holding(FeasibilityChecker& checker, const SupportPoint& a, const Eigen::VectorXd& qa,
                       const SupportPoint& b, const Eigen::VectorXd& qb);

}  // namespace cellplan
