#include "cellplan/configuration_graph.h"

#include <cassert>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cellplan {

const char* to_string(Metric metric) { return metric == Metric::kTime ? "time" : "energy"; }

ConfigurationGraph make_configuration_graph(
    int dof, const std::vector<std::vector<Eigen::VectorXd>>& layers) {
  ConfigurationGraph g;
  g.dof = dof;
  g.layer_begin.reserve(layers.size() + 1);
  g.layer_begin.push_back(0);
  for (const auto& layer : layers) g.layer_begin.push_back(g.layer_begin.back() + static_cast<int>(layer.size()));
  g.q.reserve(static_cast<std::size_t>(g.num_nodes()) * dof);
  for (const auto& layer : layers) {
    for (const Eigen::VectorXd& q : layer) {
      assert(q.size() == dof);
      g.q.insert(g.q.end(), q.data(), q.data() + dof);
    }
  }
  return g;
}

GraphMask::GraphMask(const ConfigurationGraph& g)
    : node_blocked(static_cast<std::size_t>(g.num_nodes()), 0) {
  std::size_t edges = 0;
  for (int k = 0; k + 1 < g.num_layers(); ++k) {
    edge_begin.push_back(edges);
    edges += static_cast<std::size_t>(g.layer_size(k)) * static_cast<std::size_t>(g.layer_size(k + 1));
  }
  edge_begin.push_back(edges);
  edge_blocked.assign(edges, 0);
}

double EdgeMetric::operator()(const double* qa, const double* qb) const {
  const Eigen::Index n = weight.size();
  double acc = 0.0;
  if (metric == Metric::kTime) {
    for (Eigen::Index a = 0; a < n; ++a) acc = std::max(acc, std::abs(qa[a] - qb[a]) * weight[a]);
  } else {
    for (Eigen::Index a = 0; a < n; ++a) acc += std::abs(qa[a] - qb[a]) * weight[a];
  }
  return acc;
}

EdgeMetric make_edge_metric(Metric metric, const Eigen::VectorXd& velocity_limits,
                            const Eigen::VectorXd& energy_coefficients) {
  EdgeMetric m;
  m.metric = metric;
  m.weight = (metric == Metric::kTime ? velocity_limits : energy_coefficients).cwiseInverse();
  return m;
}

namespace detail {
namespace {

/// r_jm(k) on pre-scaled coordinates x = w ⊙ q: max or sum of |x_j − x_m|.
/// N > 0 fixes the dof at compile time so the loop unrolls and vectorises.
template <int N, bool kTime>
inline double scaled_edge(const double* a, const double* b, int n) {
  const int count = N > 0 ? N : n;
  double acc = 0.0;
  for (int i = 0; i < count; ++i) {
    const double d = std::abs(a[i] - b[i]);
    acc = kTime ? std::max(acc, d) : acc + d;
  }
  return acc;
}

/// Bellman (2.2) over all layers: P(k+1, m) = min_j { r_jm(k) + P(k, j) }. Without a
/// mask the inner loop has no branch but the minimum (the first j of least cost wins,
/// as with the mask): an unreachable predecessor has P = ∞ and never wins.
template <int N, bool kTime, bool kMasked>
void bellman_sweep(const ConfigurationGraph& graph, const double* x, MinPathData& data, const GraphMask* mask) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const int n = graph.dof;
  double* P = data.P.data();
  int* h = data.h.data();
  for (int k = 0; k + 1 < graph.num_layers(); ++k) {
    const int b0 = graph.layer_begin[k], b1 = graph.layer_begin[k + 1];
    const int s0 = graph.layer_size(k), s1 = graph.layer_size(k + 1);
    const double* P0 = P + b0;
    const double* x0 = x + static_cast<std::size_t>(b0) * static_cast<std::size_t>(n);
    for (int m = 0; m < s1; ++m) {
      const double* xm = x + static_cast<std::size_t>(b1 + m) * static_cast<std::size_t>(n);
      double best = kInf;
      int arg = -1;
      if constexpr (kMasked) {
        if (mask->node_blocked[static_cast<std::size_t>(b1 + m)]) {
          P[b1 + m] = kInf;
          h[b1 + m] = -1;
          continue;
        }
        for (int j = 0; j < s0; ++j) {
          if (!(P0[j] < best)) continue;  // cannot improve; also skips unreachable nodes
          if (mask->edge_blocked[mask->edge_index(graph, k, j, m)]) continue;
          const double c = P0[j] + scaled_edge<N, kTime>(x0 + static_cast<std::size_t>(j) * static_cast<std::size_t>(n), xm, n);
          if (c < best) {
            best = c;
            arg = j;
          }
        }
      } else {
        for (int j = 0; j < s0; ++j) {
          const double c = P0[j] + scaled_edge<N, kTime>(x0 + static_cast<std::size_t>(j) * static_cast<std::size_t>(n), xm, n);
          const bool better = c < best;
          best = better ? c : best;
          arg = better ? j : arg;
        }
      }
      P[b1 + m] = best;
      h[b1 + m] = arg;
    }
  }
}

template <int N, bool kTime>
void bellman_masked(const ConfigurationGraph& graph, const double* x, MinPathData& data, const GraphMask* mask) {
  if (mask) bellman_sweep<N, kTime, true>(graph, x, data, mask);
  else bellman_sweep<N, kTime, false>(graph, x, data, mask);
}

template <bool kTime>
void bellman_dispatch(const ConfigurationGraph& graph, const double* x, MinPathData& data, const GraphMask* mask) {
  switch (graph.dof) {
    case 1: return bellman_masked<1, kTime>(graph, x, data, mask);
    case 2: return bellman_masked<2, kTime>(graph, x, data, mask);
    case 3: return bellman_masked<3, kTime>(graph, x, data, mask);
    case 4: return bellman_masked<4, kTime>(graph, x, data, mask);
    case 5: return bellman_masked<5, kTime>(graph, x, data, mask);
    case 6: return bellman_masked<6, kTime>(graph, x, data, mask);
    case 7: return bellman_masked<7, kTime>(graph, x, data, mask);
    default: return bellman_masked<0, kTime>(graph, x, data, mask);
  }
}

}  // namespace
}  // namespace detail

MinPathResult min_path(const ConfigurationGraph& graph, const EdgeMetric& metric,
                       std::optional<int> fixed_start, MinPathData& data, const GraphMask* mask) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  MinPathResult result;
  const int layers = graph.num_layers();
  if (layers == 0) return result;
  const auto nodes = static_cast<std::size_t>(graph.num_nodes());
  const int n = graph.dof;
  // Only the first layer is read before it is written; the sweep writes every other node.
  data.P.resize(nodes);
  data.h.resize(nodes);
  std::fill(data.P.begin(), data.P.begin() + graph.layer_size(0), kInf);
  std::fill(data.h.begin(), data.h.begin() + graph.layer_size(0), -1);
  // Scale once, x^a = q^a · w^a, so that an edge is a plain max (τ) or sum (ρ).
  data.scaled.resize(nodes * static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < nodes; ++i) {
    for (int a = 0; a < n; ++a) {
      data.scaled[i * n + a] = graph.q[i * n + a] * metric.weight[a];
    }
  }

  // P(0, l) = 0 for the start level(s).
  for (int l = 0; l < graph.layer_size(0); ++l) {
    if ((!fixed_start || *fixed_start == l) && !(mask && mask->node_blocked[static_cast<std::size_t>(l)])) {
      data.P[static_cast<std::size_t>(l)] = 0.0;
    }
  }
  if (metric.metric == Metric::kTime) {
    detail::bellman_dispatch<true>(graph, data.scaled.data(), data, mask);
  } else {
    detail::bellman_dispatch<false>(graph, data.scaled.data(), data, mask);
  }
  // Free right end (2.3).
  const int last = layers - 1;
  double best = kInf;
  int arg = -1;
  for (int j = 0; j < graph.layer_size(last); ++j) {
    const double P = data.P[static_cast<std::size_t>(graph.layer_begin[last] + j)];
    if (P < best) {
      best = P;
      arg = j;
    }
  }
  if (arg < 0) return result;
  // Backtrack (2.4): j*(k) = h(k+1, j*(k+1)).
  result.found = true;
  result.cost = best;
  result.sequence.assign(static_cast<std::size_t>(layers), -1);
  result.sequence[static_cast<std::size_t>(last)] = arg;
  for (int k = last; k > 0; --k) {
    const int jk = result.sequence[static_cast<std::size_t>(k)];
    result.sequence[static_cast<std::size_t>(k - 1)] =
        data.h[static_cast<std::size_t>(graph.layer_begin[k] + jk)];
  }
  return result;
}

MinPathResult min_path(const ConfigurationGraph& graph, const EdgeMetric& metric,
                       std::optional<int> fixed_start, const GraphMask* mask) {
  MinPathData data;
  return min_path(graph, metric, fixed_start, data, mask);
}

std::vector<RankedPath> k_best_paths(const ConfigurationGraph& graph, const EdgeMetric& metric,
                                     std::optional<int> fixed_start, int k, const GraphMask* mask) {
  struct Label {
    double cost;
    int pred_node;   ///< global node index in the previous layer, -1 at layer 0
    int pred_rank;   ///< which of its labels
  };
  std::vector<RankedPath> out;
  const int layers = graph.num_layers();
  if (layers == 0 || k <= 0) return out;
  const auto K = static_cast<std::size_t>(k);
  std::vector<std::vector<Label>> labels(static_cast<std::size_t>(graph.num_nodes()));
  for (int l = 0; l < graph.layer_size(0); ++l) {
    if ((!fixed_start || *fixed_start == l) && !(mask && mask->node_blocked[static_cast<std::size_t>(l)])) {
      labels[static_cast<std::size_t>(l)].push_back({0.0, -1, -1});
    }
  }
  auto better = [](const Label& a, const Label& b) {
    if (a.cost != b.cost) return a.cost < b.cost;
    if (a.pred_node != b.pred_node) return a.pred_node < b.pred_node;
    return a.pred_rank < b.pred_rank;
  };
  // Per node, the k best of the predecessors' sorted label lists, each shifted by its
  // edge: a k-way merge on a heap of the lists' heads (one entry per predecessor,
  // O(P + k log P)), not a sort of all P·k labels. The order (cost, node, rank) is total,
  // so the result is that of sorting them all.
  struct Head {
    Label label;
    double edge;
  };
  auto worse = [&](const Head& a, const Head& b) { return better(b.label, a.label); };  // max-heap → min on top
  std::vector<Label> candidates;
  std::vector<Head> heads;
  for (int layer = 0; layer + 1 < layers; ++layer) {
    const int b0 = graph.layer_begin[layer], b1 = graph.layer_begin[layer + 1];
    for (int m = 0; m < graph.layer_size(layer + 1); ++m) {
      if (mask && mask->node_blocked[static_cast<std::size_t>(b1 + m)]) continue;
      heads.clear();
      for (int j = 0; j < graph.layer_size(layer); ++j) {
        const auto& lj = labels[static_cast<std::size_t>(b0 + j)];
        if (lj.empty()) continue;
        if (mask && mask->edge_blocked[mask->edge_index(graph, layer, j, m)]) continue;
        const double r = metric(graph.config(layer, j), graph.config(layer + 1, m));
        heads.push_back({{lj[0].cost + r, b0 + j, 0}, r});
      }
      std::make_heap(heads.begin(), heads.end(), worse);
      auto& out_labels = labels[static_cast<std::size_t>(b1 + m)];
      while (out_labels.size() < K && !heads.empty()) {
        std::pop_heap(heads.begin(), heads.end(), worse);
        Head h = heads.back();
        heads.pop_back();
        out_labels.push_back(h.label);
        const auto& lj = labels[static_cast<std::size_t>(h.label.pred_node)];
        const auto next = static_cast<std::size_t>(h.label.pred_rank + 1);
        if (next < lj.size()) {
          heads.push_back({{lj[next].cost + h.edge, h.label.pred_node, static_cast<int>(next)}, h.edge});
          std::push_heap(heads.begin(), heads.end(), worse);
        }
      }
    }
  }
  const int last = layers - 1, bl = graph.layer_begin[last];
  candidates.clear();
  for (int j = 0; j < graph.layer_size(last); ++j) {
    const auto& lj = labels[static_cast<std::size_t>(bl + j)];
    for (std::size_t i = 0; i < lj.size(); ++i) candidates.push_back({lj[i].cost, bl + j, static_cast<int>(i)});
  }
  std::sort(candidates.begin(), candidates.end(), better);
  for (std::size_t c = 0; c < std::min(K, candidates.size()); ++c) {
    RankedPath p;
    p.cost = candidates[c].cost;
    p.sequence.assign(static_cast<std::size_t>(layers), -1);
    int node = candidates[c].pred_node, rank = candidates[c].pred_rank;
    for (int layer = last; layer >= 0; --layer) {
      p.sequence[static_cast<std::size_t>(layer)] = node - graph.layer_begin[layer];
      const Label& lab = labels[static_cast<std::size_t>(node)][static_cast<std::size_t>(rank)];
      node = lab.pred_node;
      rank = lab.pred_rank;
    }
    out.push_back(std::move(p));
  }
  return out;
}

double path_cost(const ConfigurationGraph& graph, const EdgeMetric& metric,
                 const std::vector<int>& sequence) {
  double c = 0.0;
  for (std::size_t k = 0; k + 1 < sequence.size(); ++k) {
    c += metric(graph.config(static_cast<int>(k), sequence[k]),
                graph.config(static_cast<int>(k + 1), sequence[k + 1]));
  }
  return c;
}

}  // namespace cellplan
