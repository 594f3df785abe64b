// The records the outputs share (plan.json, check --json, report_data.js), each written
// by one to_json so that a record has the same keys wherever it appears. nlohmann finds
// them by argument-dependent lookup: `Json j = contact;`.
#pragma once

#include "cellplan/feasibility.h"
#include "cellplan/ik_all_solutions.h"
#include "cellplan/json.h"
#include "cellplan/plan.h"
#include "cellplan/timing.h"

namespace cellplan {

/// A pair of bodies and their distance: {body_a, body_b, distance (m)}.
void to_json(Json& j, const ContactReport& contact);

/// A gripper action of the timed motion: {time (s), event, point, duration (s)}.
void to_json(Json& j, const TimedEvent& event);

/// Why a support point has no configuration: {reason, message}; reason is one of
/// outside_workspace, outside_joint_limits, orientation_outside_joint_limits.
void to_json(Json& j, const ReachabilityDiagnosis& diagnosis);

/// Where a support point comes from, in every document that lists points (plan.json,
/// check --json, the report): "given" (the cell's), "inserted" (where the motion left C
/// or collided) or "proposed" (on a curve OMPL proposed around an obstacle).
const char* support_point_kind(const SupportPoint& point);

/// A support point as check --json and the report list it: {label, lambda, kind,
/// position [x, y, z] (m, in W), reachable, unreachable (the diagnosis record, or null),
/// configurations (how many), collision_free (how many; null when nothing was checked)}.
/// plan.json's record (to_json of SupportPointResult, plan_output.h) holds these and the
/// configurations themselves.
Json support_point_summary(const SupportPointResult& point, bool collision_checked);

/// The closest approach along the planned motion: the contact record and the time (s)
/// where it is met; null when nothing was measured.
Json closest_approach_to_json(const ContactReport& contact, double time);

}  // namespace cellplan
