// What one run of the pipeline plans. The loaded cell — robot model, planning group, IK
// solver, tool, scene, task settings — is referenced, never copied; what a run may change
// is held by value: the support points of C, the start, the planner options. The
// pick-and-place flow's runs (a stretch along its straight curve, a proposal timed with
// its neighbours, the assembled curve) are such small values over the one loaded cell.
//
// The stages that plan_cell runs (ELMO, node checks, insertion, candidate selection,
// timing, motion check, dynamics, delivery check) read the run's options and points from
// here, never `cell.planner` or `cell.support_points` (Style.StagesReadTheRunNotTheCell).
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cellplan/cell.h"

namespace cellplan {

struct PlanningProblem {
  const Cell& cell;                          ///< the loaded model and scene (outlives the problem)
  std::vector<SupportPoint> support_points;  ///< C's support points of this run
  std::optional<Eigen::VectorXd> start;      ///< the robot's joint vector before the motion
  PlannerOptions planner;                    ///< this run's options

  /// The cell as loaded: its own support points, start and options.
  explicit PlanningProblem(const Cell& c) : cell(c), support_points(c.support_points), start(c.start), planner(c.planner) {}
  /// Other support points and start over the cell, with its options.
  PlanningProblem(const Cell& c, std::vector<SupportPoint> points, std::optional<Eigen::VectorXd> start_q)
      : cell(c), support_points(std::move(points)), start(std::move(start_q)), planner(c.planner) {}
  PlanningProblem(const PlanningProblem&) = default;
  PlanningProblem& operator=(const PlanningProblem&) = delete;
};

}  // namespace cellplan
