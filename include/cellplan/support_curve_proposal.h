// OMPL proposes support curves around obstacles (pick-and-place tasks).
//
// Where the curve C between two consecutive given poses is infeasible — no
// collision-free configuration sequence along it, even with inserted points — OMPL
// plans a collision-free joint-space motion between the free configurations of the
// two poses, with validity and motion checks from the collision stage
// (FeasibilityChecker: the same continuous checks as the graph's edges). The path is
// simplified (vertex reduction, shortcutting), and the guided frame's trace along it
// becomes the support points of a new stretch of C, at a spacing along the trace.
// OMPL only proposes the curve: the final motion comes from ELMO, MINPATH, insertion
// and SOTOS like any other.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/feasibility.h"
#include "cellplan/planner.h"

namespace cellplan {

struct JointPathProposal {
  bool solved = false;
  std::string message;                    ///< why not, when not solved
  std::vector<Eigen::VectorXd> waypoints;  ///< the simplified joint path
  double planning_ms = 0.0;
  double joint_length = 0.0;              ///< Σ |Δq| (rad, m)
};

/// Plans a collision-free joint path from any of `starts` to any of `goals` with the
/// planner of `options` (deterministic for a seed: bounded by iterations, with the
/// time limit as a safety net). OMPL's random seed is global: it is set from `seed` on
/// every call, and the whole search holds a process-wide lock, so concurrent calls (the
/// plans of a layout sweep) cannot draw from each other's generator. Every state and
/// motion is checked with what the hand holds on the stretch (holding.h).
JointPathProposal propose_joint_path(const Cell& cell, FeasibilityChecker& checker,
                                     const std::vector<Eigen::VectorXd>& starts,
                                     const std::vector<Eigen::VectorXd>& goals,
                                     const ProposalOptions& options, std::uint64_t seed,
                                     const Holding& holding = {});

/// A joint path pulled taut for the traversal time, deterministically: the path is cut
/// into pieces of at most `piece` of τ (the paper's time criterion, max_a |Δq_a| / v_a,
/// `inv_v` = 1 / v), then `sweeps` passes move every interior point towards the middle
/// of its neighbours (the whole way, half or a quarter), a move kept only when both of
/// its motions pass the continuous check and τ does not grow; last, every point whose
/// neighbours see each other freely is dropped. Moving a point to its neighbours' middle
/// never lengthens the path in any norm, so τ never grows; the path slides along the
/// obstacles to the locally shortest one of its way around them, whatever the seed that
/// found it. The ends stay where they are.
std::vector<Eigen::VectorXd> relax_joint_path(FeasibilityChecker& checker, std::vector<Eigen::VectorXd> path,
                                              const Eigen::VectorXd& inv_v, double piece, int sweeps, double margin,
                                              const Holding& holding = {});

/// The joint path pulled like a string: from the start, every point whose neighbours
/// (the last point kept and the next) see each other by the continuous check is dropped.
/// τ and the length never grow (the triangle inequality).
std::vector<Eigen::VectorXd> pull_joint_path(FeasibilityChecker& checker, const std::vector<Eigen::VectorXd>& path,
                                             const Holding& holding = {});

/// τ of a joint path: Σ over its segments of max_a |Δq_a| * inv_v[a].
double traversal_time(const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& inv_v);

/// Benchmarks OMPL's planners (RRTConnect, RRTstar, PRMstar; the optimizing
/// ones with the traversal-time objective) on the joint-space query from `starts` to
/// `goals`, `runs` runs each, and writes OMPL's benchmark log (Planner Arena reads it;
/// `ompl_benchmark_statistics.py` turns it into a database). Throws on I/O failure.
void write_ompl_benchmark_log(const Cell& cell, FeasibilityChecker& checker, const std::vector<Eigen::VectorXd>& starts,
                              const std::vector<Eigen::VectorXd>& goals, const std::string& path, int runs,
                              double time_limit, std::uint64_t seed);

/// Support points along the guided frame's trace of a joint path: every
/// `spacing` metres of the trace (and at least one per waypoint turn), excluding the
/// ends, with λ between lambda_from and lambda_to by arc length.
std::vector<SupportPoint> support_points_along(const Cell& cell, const std::vector<Eigen::VectorXd>& path,
                                               double spacing, double lambda_from, double lambda_to,
                                               const std::string& label_prefix);

}  // namespace cellplan
