#include "cellplan/feasible_graph.h"

#include "cellplan/holding.h"

namespace cellplan {

Eigen::VectorXd FeasibleGraph::config(int k, int j) const {
  return Eigen::Map<const Eigen::VectorXd>(graph.config(k, j), graph.dof);
}

bool FeasibleGraph::node_free(int k, int j) const {
  return !mask.node_blocked[static_cast<std::size_t>(graph.layer_begin[static_cast<std::size_t>(k)] + j)];
}

bool FeasibleGraph::edge_free(int k, int j, int m, FeasibilityChecker& checker) {
  const std::size_t e = mask.edge_index(graph, k, j, m);
  if (edge_state[e] == EdgeState::kUnchecked) {
    const Eigen::VectorXd qa = config(k, j), qb = config(k + 1, m);
    const MotionReport r = checker.check_motion(
        qa, qb, motion_holding(checker, points[static_cast<std::size_t>(k)], qa, points[static_cast<std::size_t>(k + 1)], qb));
    ++edge_checks;
    edge_state[e] = r.feasible ? EdgeState::kFree : EdgeState::kBlocked;
    if (!r.feasible) {
      mask.edge_blocked[e] = 1;
      blocked.push_back(BlockedEdge{k, j, m, r.s_blocked, r.contact});
    }
  }
  return edge_state[e] == EdgeState::kFree;
}

bool FeasibleGraph::sequence_free(const std::vector<int>& seq, FeasibilityChecker* checker) {
  for (int k = 0; k < graph.num_layers(); ++k) {
    if (!node_free(k, seq[static_cast<std::size_t>(k)])) return false;
  }
  if (!checker) return true;
  for (int k = 0; k + 1 < graph.num_layers(); ++k) {
    if (!edge_free(k, seq[static_cast<std::size_t>(k)], seq[static_cast<std::size_t>(k + 1)], *checker)) return false;
  }
  return true;
}

FeasibleGraph make_feasible_graph(const std::vector<SupportPointResult>& points, int dof) {
  std::vector<std::vector<Eigen::VectorXd>> layers;
  FeasibleGraph g;
  for (const SupportPointResult& p : points) {
    g.points.push_back(p.point);
    std::vector<Eigen::VectorXd> layer;
    for (const Configuration& c : p.ik.configurations) layer.push_back(c.q);
    layers.push_back(std::move(layer));
  }
  g.graph = make_configuration_graph(dof, layers);
  g.mask = GraphMask(g.graph);
  g.edge_state.assign(g.mask.num_edges(), EdgeState::kUnchecked);
  for (int k = 0; k < g.graph.num_layers(); ++k) {
    const auto& contacts = points[static_cast<std::size_t>(k)].contacts;
    for (std::size_t j = 0; j < contacts.size(); ++j) {
      if (contacts[j].collision) {
        g.mask.node_blocked[static_cast<std::size_t>(g.graph.layer_begin[static_cast<std::size_t>(k)]) + j] = 1;
        ++g.infeasible_nodes;
      }
    }
  }
  return g;
}

MinPathResult feasible_min_path(FeasibleGraph& g, const EdgeMetric& metric, std::optional<int> fixed_start,
                                FeasibilityChecker* checker, bool lazy) {
  if (!checker) return min_path(g.graph, metric, fixed_start, &g.mask);
  if (!lazy) {
    for (int k = 0; k + 1 < g.graph.num_layers(); ++k) {
      for (int j = 0; j < g.graph.layer_size(k); ++j) {
        for (int m = 0; m < g.graph.layer_size(k + 1); ++m) {
          if (g.node_free(k, j) && g.node_free(k + 1, m)) g.edge_free(k, j, m, *checker);
        }
      }
    }
    return min_path(g.graph, metric, fixed_start, &g.mask);
  }
  for (;;) {
    const MinPathResult path = min_path(g.graph, metric, fixed_start, &g.mask);
    if (!path.found) return path;
    bool all_free = true;
    for (int k = 0; k + 1 < g.graph.num_layers() && all_free; ++k) {
      all_free = g.edge_free(k, path.sequence[static_cast<std::size_t>(k)], path.sequence[static_cast<std::size_t>(k + 1)], *checker);
    }
    if (all_free) return path;
  }
}

int blocked_stretch(FeasibleGraph& g, FeasibilityChecker& checker) {
  for (int k = 0; k + 1 < g.graph.num_layers(); ++k) {
    bool any_free = false, any_pair = false;
    for (int j = 0; j < g.graph.layer_size(k) && !any_free; ++j) {
      for (int m = 0; m < g.graph.layer_size(k + 1) && !any_free; ++m) {
        if (!g.node_free(k, j) || !g.node_free(k + 1, m)) continue;
        any_pair = true;
        any_free = g.edge_free(k, j, m, checker);
      }
    }
    if (any_pair && !any_free) return k;
  }
  return -1;
}

}  // namespace cellplan
