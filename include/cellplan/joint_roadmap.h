// A deterministic joint-space roadmap for a blocked stretch: a proposal that does not
// depend on the seed.
//
// OMPL's proposals are random: each seed's RRTConnect finds some way round the obstacle,
// and the relaxation (relax_joint_path) pulls it taut only within its own way round, so
// the cycle time still swings with the seed (docs/proposals.md). The roadmap is the
// deterministic counterpart (lazy PRM over a Halton sequence, as in Janson, Ichter and
// Pavone's deterministic sampling-based planning): the same points in the joint limits
// for every seed, each joined to its nearest neighbours by τ, the paper's time criterion
// (max_a |Δq_a| / v_a), and the τ-shortest path from the start to any goal found lazily —
// Dijkstra over the roadmap, then only the path's own points and motions checked; a
// blocked one is dropped and the search repeated. Its path is the τ-best way round at the
// roadmap's resolution, whatever the seed; relaxed like every proposal, it sets a bound
// on the cycle time that every seed meets.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "cellplan/cell.h"
#include "cellplan/feasibility.h"
#include "cellplan/support_curve_proposal.h"

namespace cellplan {

struct RoadmapOptions {
  int points = 300;     ///< Halton points in the joint limits (continuous joints: one turn)
  int neighbours = 12;  ///< each point joined to this many nearest by τ (and they to it)
  int max_rounds = 2000;  ///< lazy searches per path before giving up
  /// Paths: after the first, each avoids the interior points of those before (another
  /// way round, which τ alone ranks wrongly when accelerations count).
  int alternatives = 3;
};

/// `options.alternatives` joint paths on the roadmap from any of `starts` to any of
/// `goals` (the ends taken as free): the τ-shortest collision-free one, then the
/// τ-shortest of those that avoid the interior points of the paths before; every motion
/// proven free by the continuous check with what the hand holds. Deterministic: it
/// depends on the cell, the ends and the options only. An entry is `solved` false, with
/// a message, when the roadmap holds no such path (then neither do the later ones).
std::vector<JointPathProposal> roadmap_joint_paths(const Cell& cell, FeasibilityChecker& checker,
                                                  const std::vector<Eigen::VectorXd>& starts,
                                                  const std::vector<Eigen::VectorXd>& goals, const RoadmapOptions& options,
                                                  const Holding& holding = {});

/// The k-th point (k ≥ 0) of the Halton sequence in [0, 1)^dims (bases: the first primes).
Eigen::VectorXd halton_point(long long k, int dims);

}  // namespace cellplan
