// `cellplan check`: the deployment verdict of a cell before it is built.
#pragma once

#include <string>
#include <vector>

#include "cellplan/json.h"
#include "cellplan/planner.h"

namespace cellplan {

struct JointMargin {
  double to_lower = 0.0, to_upper = 0.0;  ///< smallest distance of the motion to each bound (rad or m)
  double velocity_ratio = 0.0;            ///< peak |q̇| / v_max
  double torque_ratio = 0.0;              ///< peak |τ| / effort limit
};

struct CheckVerdict {
  bool deployable = false;
  std::vector<std::string> reasons;  ///< why not (empty when deployable)
  /// Deployable but worth a look: a joint closer to a limit than planner.joint_margin.
  std::vector<std::string> warnings;
  std::vector<JointMargin> joints;   ///< of the planned motion (empty when not planned)
};

/// Deployable: every support point reachable, a collision-free plan (when collision
/// checking is on) keeping the clearance, velocities within v_max, positions within
/// the joint limits and torques within the effort limits.
CheckVerdict check_verdict(const Cell& cell, const Plan& plan);

/// The verdict as a readable table.
std::string check_table(const Cell& cell, const Plan& plan, const CheckVerdict& verdict);

/// The same as JSON.
Json check_to_json(const Cell& cell, const Plan& plan, const CheckVerdict& verdict);

}  // namespace cellplan
