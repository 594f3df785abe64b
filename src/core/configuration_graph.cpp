#include "cellplan/configuration_graph.h"

#include <cassert>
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

MinPathResult min_path(const ConfigurationGraph& graph, const EdgeMetric& metric,
                       std::optional<int> fixed_start, MinPathData& data) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  MinPathResult result;
  const int layers = graph.num_layers();
  if (layers == 0) return result;
  data.P.assign(static_cast<std::size_t>(graph.num_nodes()), kInf);
  data.h.assign(static_cast<std::size_t>(graph.num_nodes()), -1);

  // P(0, l) = 0 for the start level(s).
  for (int l = 0; l < graph.layer_size(0); ++l) {
    if (!fixed_start || *fixed_start == l) data.P[static_cast<std::size_t>(l)] = 0.0;
  }
  // Bellman (2.2): P(k+1, m) = min_j { r_jm(k) + P(k, j) }.
  for (int k = 0; k + 1 < layers; ++k) {
    const int b0 = graph.layer_begin[k], b1 = graph.layer_begin[k + 1];
    const int s0 = graph.layer_size(k), s1 = graph.layer_size(k + 1);
    for (int m = 0; m < s1; ++m) {
      const double* qm = graph.config(k + 1, m);
      double best = kInf;
      int arg = -1;
      for (int j = 0; j < s0; ++j) {
        const double Pj = data.P[static_cast<std::size_t>(b0 + j)];
        if (!(Pj < best)) continue;  // cannot improve (also skips unreachable nodes)
        const double c = Pj + metric(graph.config(k, j), qm);
        if (c < best) {
          best = c;
          arg = j;
        }
      }
      data.P[static_cast<std::size_t>(b1 + m)] = best;
      data.h[static_cast<std::size_t>(b1 + m)] = arg;
    }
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
                       std::optional<int> fixed_start) {
  MinPathData data;
  return min_path(graph, metric, fixed_start, data);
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
