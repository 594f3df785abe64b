// MINPATH: the graph Γ_L of possible configuration sequences and the optimal
// sequence by Bellman's dynamic programming (the paper's section 2).
//
// Node (k, j) is configuration j at support point k = 0..M; an edge
// [(k, j), (k+1, m)] is an elementary motion with length
//   τ_jm(k) = max_a |q^a_j(k) − q^a_m(k+1)| / v^a_max   (quasi time-optimal), or
//   ρ_jm(k) = Σ_a   |q^a_j(k) − q^a_m(k+1)| / d^a       (quasi energy-optimal).
// Bellman (2.2): P(k+1, m) = min_j { r_jm(k) + P(k, j) }, with predecessor
// h(k+1, m); free right end (2.3); backtrack (2.4). The start is fixed or free.
// Storage is flat: configurations node-major in one array, P and h per node.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace cellplan {

/// Layered graph: layer k holds the configurations of support point k.
struct ConfigurationGraph {
  int dof = 0;
  std::vector<int> layer_begin;  ///< node index of (k, 0); size = layers + 1
  std::vector<double> q;         ///< node-major, dof entries per node

  int num_layers() const { return static_cast<int>(layer_begin.size()) - 1; }
  int layer_size(int k) const { return layer_begin[k + 1] - layer_begin[k]; }
  int num_nodes() const { return layer_begin.back(); }
  const double* config(int k, int j) const { return &q[(layer_begin[k] + j) * dof]; }
};

/// Builds Γ_L from the configurations of each support point (layer k = point k).
ConfigurationGraph make_configuration_graph(int dof,
                                            const std::vector<std::vector<Eigen::VectorXd>>& layers);

/// Feasibility of the nodes and edges of Γ_L (from collision checking). Edge
/// (k, j, m) = [(k, j), (k+1, m)] has index edge_begin[k] + j·s_{k+1} + m.
struct GraphMask {
  std::vector<std::uint8_t> node_blocked;  ///< per node
  std::vector<std::uint8_t> edge_blocked;  ///< per edge
  std::vector<std::size_t> edge_begin;     ///< per layer pair, size layers

  explicit GraphMask(const ConfigurationGraph& graph);
  GraphMask() = default;
  std::size_t edge_index(const ConfigurationGraph& g, int k, int j, int m) const {
    return edge_begin[static_cast<std::size_t>(k)] + static_cast<std::size_t>(j) * static_cast<std::size_t>(g.layer_size(k + 1)) +
           static_cast<std::size_t>(m);
  }
  std::size_t num_edges() const { return edge_blocked.size(); }
};

enum class Metric { kTime, kEnergy };
const char* to_string(Metric metric);

/// Edge length r_jm(k): τ with weights 1/v^a_max, ρ with weights 1/d^a.
struct EdgeMetric {
  Metric metric = Metric::kTime;
  Eigen::VectorXd weight;  ///< 1/v_max (time) or 1/d (energy), size dof

  double operator()(const double* qa, const double* qb) const;
};

EdgeMetric make_edge_metric(Metric metric, const Eigen::VectorXd& velocity_limits,
                            const Eigen::VectorXd& energy_coefficients);

struct MinPathResult {
  bool found = false;
  std::vector<int> sequence;  ///< j*(k), k = 0..M
  double cost = 0.0;          ///< P(M)
};

/// Scratch of MINPATH, reusable across calls without allocation.
struct MinPathData {
  std::vector<double> P;   ///< P(k, j) per node
  std::vector<int> h;      ///< predecessor index within layer k-1, per node
  std::vector<double> scaled;  ///< q^a · w^a per node, so an edge is a max or a sum
};

/// Bellman DP over Γ_L. fixed_start: index in layer 0 of the start configuration
/// (the paper's "start level"), or nullopt to minimise over l ∈ J_0.
/// With a mask, blocked nodes and edges are left out (feasible subgraph).
MinPathResult min_path(const ConfigurationGraph& graph, const EdgeMetric& metric,
                       std::optional<int> fixed_start, MinPathData& data,
                       const GraphMask* mask = nullptr);
MinPathResult min_path(const ConfigurationGraph& graph, const EdgeMetric& metric,
                       std::optional<int> fixed_start, const GraphMask* mask = nullptr);

/// One of the k best sequences.
struct RankedPath {
  std::vector<int> sequence;
  double cost = 0.0;
};

/// The k shortest paths through Γ_L (k-best Bellman: every node keeps its k best
/// labels), best first; ties broken by the predecessor's index, so the order is
/// deterministic. The first equals min_path's result.
std::vector<RankedPath> k_best_paths(const ConfigurationGraph& graph, const EdgeMetric& metric,
                                     std::optional<int> fixed_start, int k,
                                     const GraphMask* mask = nullptr);

/// Σ_k r_{j(k) j(k+1)}(k) of a given sequence.
double path_cost(const ConfigurationGraph& graph, const EdgeMetric& metric,
                 const std::vector<int>& sequence);

}  // namespace cellplan
