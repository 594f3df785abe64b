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
  double torque_ratio = 0.0;              ///< peak against the torque limit in force (torque_ratios)
};

/// Per joint, the motion's peak torque against the limit the timing kept: with
/// planner.torque_limits, peak |M^s| (drive side) / the cell's limit; otherwise peak |τ| /
/// the URDF's effort. NaN where the torques or the limit are unknown (and where it is 0).
Eigen::VectorXd torque_ratios(const Cell& cell, const Plan& plan);

struct CheckVerdict {
  bool deployable = false;
  std::vector<std::string> reasons;  ///< why not (empty when deployable)
  /// Every warning of the plan and the loader (unknown or placeholder efforts, missing
  /// inertials, repaired meshes, inserted points, a kinematic-only cycle time, ...) and the
  /// verdict's own: a joint closer to a limit than planner.joint_margin. The one list that
  /// plan.json, check (text and --json), the report and Python show.
  std::vector<std::string> warnings;
  /// What the verdict could not check about the drive torques (unknown masses, unknown or
  /// placeholder efforts): a deployable cell is then "DEPLOYABLE (torques
  /// not verified: ...)".
  std::vector<std::string> torques_not_verified;
  std::vector<JointMargin> joints;   ///< of the planned motion (empty when not planned)
};

/// Deployable: every support point reachable, a collision-free plan (when collision
/// checking is on) keeping the clearance, velocities within v_max, positions within
/// the joint limits and torques within the effort limits.
CheckVerdict check_verdict(const Cell& cell, const Plan& plan);

/// "DEPLOYABLE", "DEPLOYABLE (torques not verified: ...)" or "NOT DEPLOYABLE".
std::string verdict_text(const CheckVerdict& verdict);

/// The verdict as JSON: `cellplan check --json`, and check.json in a plan folder (what
/// `check --plan DIR` shows without planning again).
Json check_to_json(const Cell& cell, const Plan& plan, const CheckVerdict& verdict);

/// The readable table of a check document (check_to_json's): one renderer for a fresh
/// check and for a plan folder's check.json.
std::string check_text(const Json& document);

/// The check document a plan folder holds (DIR/check.json, written by `cellplan plan`),
/// for `check CELL --plan DIR`: refused (InputError naming the file and field) when it is
/// missing, not a check document, or planned from other files than the cell's as they
/// are now (cell_fingerprint). Its `from_plan` names DIR.
Json read_check_document(const std::string& dir, const Cell& cell);

/// check_text of check_to_json.
std::string check_table(const Cell& cell, const Plan& plan, const CheckVerdict& verdict);

}  // namespace cellplan
