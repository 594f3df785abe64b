// Γ_L with what collision checking found: the layered graph of the support points'
// configurations, its infeasible nodes, and the cache of continuous edge checks, so that
// no elementary motion is checked twice. MINPATH runs on the feasible subgraph.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cellplan/configuration_graph.h"
#include "cellplan/feasibility.h"
#include "cellplan/plan.h"

namespace cellplan {

struct FeasibleGraph {
  ConfigurationGraph graph;
  GraphMask mask;                     ///< blocked nodes and (checked) blocked edges
  std::vector<EdgeState> edge_state;  ///< per edge
  std::vector<BlockedEdge> blocked;   ///< edges found blocked, in the order checked
  long long edge_checks = 0;          ///< continuous checks made
  int infeasible_nodes = 0;
  std::vector<SupportPoint> points;   ///< layer k's point: what the hand holds (holding.h)

  Eigen::VectorXd config(int k, int j) const;
  bool node_free(int k, int j) const;
  /// The continuous check of elementary motion [(k, j), (k+1, m)], made once and cached.
  bool edge_free(int k, int j, int m, FeasibilityChecker& checker);
  /// Every node of the sequence free and, with a checker, every elementary motion.
  bool sequence_free(const std::vector<int>& sequence, FeasibilityChecker* checker);
};

/// Γ_L of the points (layer k = point k) with the nodes their contacts block.
FeasibleGraph make_feasible_graph(const std::vector<SupportPointResult>& points, int dof);

/// MINPATH over the feasible subgraph. Lazy: solve, check the path's unknown edges,
/// re-solve after a blocked one; eager: check every edge between free nodes first. Both
/// return the same optimum. Without a checker only the node mask applies.
MinPathResult feasible_min_path(FeasibleGraph& graph, const EdgeMetric& metric, std::optional<int> fixed_start,
                                FeasibilityChecker* checker, bool lazy);

/// The first stretch k (points k → k+1) on which every motion between free nodes
/// collides, or −1. Checks (and caches) edges until it finds a free one per stretch.
int blocked_stretch(FeasibleGraph& graph, FeasibilityChecker& checker);

}  // namespace cellplan
