// MINPATH against exhaustive enumeration on seeded random small graphs.
#include "cellplan/configuration_graph.h"

#include <cmath>
#include <algorithm>
#include <functional>
#include <set>

#include <gtest/gtest.h>

#include "cellplan/random.h"

namespace cellplan {
namespace {

struct Brute {
  double cost = HUGE_VAL;
  std::vector<int> sequence;
};

Brute brute_force(const ConfigurationGraph& g, const EdgeMetric& m, std::optional<int> start) {
  Brute best;
  std::vector<int> seq(static_cast<std::size_t>(g.num_layers()));
  std::function<void(int)> rec = [&](int k) {
    if (k == g.num_layers()) {
      const double c = path_cost(g, m, seq);
      if (c < best.cost) {
        best.cost = c;
        best.sequence = seq;
      }
      return;
    }
    for (int j = 0; j < g.layer_size(k); ++j) {
      if (k == 0 && start && j != *start) continue;
      seq[static_cast<std::size_t>(k)] = j;
      rec(k + 1);
    }
  };
  rec(0);
  return best;
}

/// Layers of 1–4 random configurations each, coordinates in [−3, 3].
std::vector<std::vector<Eigen::VectorXd>> random_layers(Rng& rng, int layers, int dof) {
  std::vector<std::vector<Eigen::VectorXd>> q(static_cast<std::size_t>(layers));
  for (auto& layer : q) {
    const int s = 1 + static_cast<int>(rng.next() % 4);
    for (int j = 0; j < s; ++j) {
      Eigen::VectorXd v(dof);
      for (int a = 0; a < dof; ++a) v[a] = rng.uniform(-3, 3);
      layer.push_back(v);
    }
  }
  return q;
}

TEST(MinPath, EqualsBruteForceOnRandomGraphs) {
  Rng rng(31);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int layers = 1 + static_cast<int>(rng.next() % 6);
    const int dof = 1 + static_cast<int>(rng.next() % 4);
    const std::vector<std::vector<Eigen::VectorXd>> q = random_layers(rng, layers, dof);
    const ConfigurationGraph g = make_configuration_graph(dof, q);
    Eigen::VectorXd v(dof), d(dof);
    for (int a = 0; a < dof; ++a) {
      v[a] = rng.uniform(0.2, 3);
      d[a] = rng.uniform(0.2, 3);
    }
    for (Metric metric : {Metric::kTime, Metric::kEnergy}) {
      const EdgeMetric m = make_edge_metric(metric, v, d);
      std::vector<std::optional<int>> starts{std::nullopt};
      for (int l = 0; l < g.layer_size(0); ++l) starts.emplace_back(l);
      for (const auto& start : starts) {
        const MinPathResult r = min_path(g, m, start);
        const Brute b = brute_force(g, m, start);
        ASSERT_TRUE(r.found);
        EXPECT_NEAR(r.cost, b.cost, 1e-12);
        EXPECT_NEAR(path_cost(g, m, r.sequence), r.cost, 1e-12);
        if (start) {
          EXPECT_EQ(r.sequence.front(), *start);
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

/// Every sequence's cost, sorted.
std::vector<double> all_costs(const ConfigurationGraph& g, const EdgeMetric& m, std::optional<int> start) {
  std::vector<double> costs;
  std::vector<int> seq(static_cast<std::size_t>(g.num_layers()));
  std::function<void(int)> rec = [&](int k) {
    if (k == g.num_layers()) {
      costs.push_back(path_cost(g, m, seq));
      return;
    }
    for (int j = 0; j < g.layer_size(k); ++j) {
      if (k == 0 && start && j != *start) continue;
      seq[static_cast<std::size_t>(k)] = j;
      rec(k + 1);
    }
  };
  rec(0);
  std::sort(costs.begin(), costs.end());
  return costs;
}

TEST(KBestPaths, EqualBruteForceEnumerationOnRandomGraphs) {
  Rng rng(41);
  for (int trial = 0; trial < 200; ++trial) {
    const int layers = 1 + static_cast<int>(rng.next() % 5), dof = 1 + static_cast<int>(rng.next() % 3);
    const std::vector<std::vector<Eigen::VectorXd>> q = random_layers(rng, layers, dof);
    const ConfigurationGraph g = make_configuration_graph(dof, q);
    const Metric metric = trial % 2 ? Metric::kTime : Metric::kEnergy;
    const EdgeMetric m = make_edge_metric(metric, Eigen::VectorXd::Ones(dof), Eigen::VectorXd::Constant(dof, 0.7));
    const std::optional<int> start = trial % 3 == 0 ? std::optional<int>(0) : std::nullopt;
    const int k = 1 + static_cast<int>(rng.next() % 12);
    const auto ranked = k_best_paths(g, m, start, k);
    const auto costs = all_costs(g, m, start);
    ASSERT_EQ(ranked.size(), std::min<std::size_t>(static_cast<std::size_t>(k), costs.size()));
    std::set<std::vector<int>> distinct;
    for (std::size_t i = 0; i < ranked.size(); ++i) {
      EXPECT_NEAR(ranked[i].cost, costs[i], 1e-12) << "rank " << i;
      EXPECT_NEAR(path_cost(g, m, ranked[i].sequence), ranked[i].cost, 1e-12);
      if (start) {
        EXPECT_EQ(ranked[i].sequence.front(), *start);
      }
      distinct.insert(ranked[i].sequence);
    }
    EXPECT_EQ(distinct.size(), ranked.size());
    EXPECT_NEAR(ranked.front().cost, min_path(g, m, start).cost, 1e-12);
  }
}

TEST(MinPath, EdgeLengthsAreTauAndRho) {
  const EdgeMetric tau = make_edge_metric(Metric::kTime, Eigen::Vector2d(1, 0.5), Eigen::Vector2d(1, 1));
  const EdgeMetric rho = make_edge_metric(Metric::kEnergy, Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 4));
  const double a[2] = {0, 0}, b[2] = {0.3, -0.4};
  EXPECT_DOUBLE_EQ(tau(a, b), 0.8);          // max(0.3/1, 0.4/0.5)
  EXPECT_DOUBLE_EQ(rho(a, b), 0.15 + 0.1);   // 0.3/2 + 0.4/4
}

TEST(MinPath, EmptyLayerHasNoPath) {
  std::vector<std::vector<Eigen::VectorXd>> q(3);
  q[0].push_back(Eigen::VectorXd::Zero(2));
  q[2].push_back(Eigen::VectorXd::Zero(2));
  const ConfigurationGraph g = make_configuration_graph(2, q);
  const EdgeMetric m = make_edge_metric(Metric::kTime, Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1));
  EXPECT_FALSE(min_path(g, m, std::nullopt).found);
}

TEST(MinPath, ScratchDataIsReusable) {
  Rng rng(8);
  std::vector<std::vector<Eigen::VectorXd>> q(50);
  for (auto& layer : q) {
    for (int j = 0; j < 5; ++j) layer.push_back(Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
  }
  const ConfigurationGraph g = make_configuration_graph(3, q);
  const EdgeMetric m = make_edge_metric(Metric::kTime, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 1, 1));
  MinPathData data;
  const MinPathResult a = min_path(g, m, std::nullopt, data);
  const MinPathResult b = min_path(g, m, 2, data);
  const MinPathResult c = min_path(g, m, std::nullopt, data);
  EXPECT_EQ(a.sequence, c.sequence);
  EXPECT_EQ(a.cost, c.cost);
  EXPECT_GE(b.cost, a.cost);
}

}  // namespace
}  // namespace cellplan
