// The outputs of a plan: plan.json (see the README for its fields) and the
// readable summary printed by the CLI.
#pragma once

#include <string>

#include "cellplan/check_report.h"
#include "cellplan/json.h"
#include "cellplan/output_folder.h"
#include "cellplan/planner.h"

namespace cellplan {

/// A support point of plan.json: label, λ, pose, kind, its configurations (with their
/// singularity and collision records) and, when unreachable, why.
void to_json(Json& j, const SupportPointResult& point);
/// A stretch between two given points of a pick-and-place: its curve, proposals and times.
void to_json(Json& j, const StretchReport& stretch);

/// plan.json as a document. "timings_ms" is the last member, the only one that
/// differs between two runs of the same cell and seed.
Json plan_to_json(const Cell& cell, const Plan& plan);
/// The same with the plan's verdict (check_verdict) given: its warnings are plan.json's.
Json plan_to_json(const Cell& cell, const Plan& plan, const CheckVerdict& verdict);

/// The gripper actions of a timed motion: [{time, event, point, duration}].
Json events_to_json(const TimingResult& timing);

/// trajectory.json: the delivered motion exactly, as its piecewise polynomials
/// (trajectory.h): {dof, joint_names, order, knots t_0..t_M, coefficients (piece-major,
/// then joint, `order` per joint, in powers of t − t_k)}; numbers round-trip exactly.
Json trajectory_to_json(const Cell& cell, const Trajectory& trajectory);

/// trajectory.csv: t, q1..qn, qd1..qdn, qdd1..qddn, tau1..taun (drive moments),
/// power1..powern (joint torque · q̇), one row per output sample.
std::string trajectory_csv(const Cell& cell, const Plan& plan);

/// events.csv: the gripper actions (t, event close|open, point, duration), when the task has them.
std::string events_csv(const Cell& cell, const Plan& plan);

/// The files of a plan into an output folder: plan.json and check.json always,
/// trajectory.csv and .json when the plan succeeded, and the report. Returns the plan's
/// verdict, computed once for all of them (and for plan_summary).
CheckVerdict add_plan_outputs(OutputFolder& out, const Cell& cell, const Plan& plan);

/// add_plan_outputs into a new OutputFolder(dir), committed.
void write_plan_outputs(const std::string& dir, const Cell& cell, const Plan& plan);

/// Per support point the configurations found, the chosen sequence and the cost; the
/// verdict's warnings last.
std::string plan_summary(const Cell& cell, const Plan& plan, const CheckVerdict& verdict);

}  // namespace cellplan
