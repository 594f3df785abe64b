// ELMO — every configuration at every support point (the paper's program ELMO, section 1),
// and node feasibility: which of those configurations keep the clearance.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "cellplan/cell.h"
#include "cellplan/feasibility.h"
#include "cellplan/plan.h"
#include "cellplan/planning_problem.h"
#include "cellplan/random.h"

namespace cellplan {

/// ELMO at one target with the IK options `ik`, over the free tool-axis rotations when
/// the cell has them.
IkResult free_axis_ik(const Cell& cell, const IkOptions& ik, const PoseTarget& target,
                      const std::vector<Eigen::VectorXd>& seeds, Rng& rng);

/// ELMO at one support point with the given continuation seeds; the random stream is
/// derived from the run's seed and `stream`. Sets the diagnosis when nothing is found.
SupportPointResult solve_support_point(const PlanningProblem& problem, const SupportPoint& point,
                                       const std::vector<Eigen::VectorXd>& seeds, std::uint64_t stream);

/// All configurations of every support point (ELMO over the whole curve), with
/// continuation when enabled. Points that do not depend on each other (no continuation,
/// or the analytic solver) are solved on the run's threads.
std::vector<SupportPointResult> elmo(const PlanningProblem& problem);

/// Node feasibility: the contact report of each configuration of the point (none
/// without a checker). A 2π copy of a configuration places the links exactly where the
/// original does and shares its check. Returns the number of checks made.
long long check_nodes(const Cell& cell, SupportPointResult& point, FeasibilityChecker* checker);

/// check_nodes at every point, split over the run's threads (planner.threads) with a
/// fork of the checker each; the same answers on any number of threads.
long long check_all_nodes(const PlanningProblem& problem, std::vector<SupportPointResult>& points,
                          FeasibilityChecker* checker);

/// The index in the first point's configurations nearest (Euclidean) to `start` (the
/// run's task.start) — the paper's "start level" — or none without a start.
std::optional<int> start_configuration(const std::optional<Eigen::VectorXd>& start, const SupportPointResult& first);

}  // namespace cellplan
