#include "cellplan/joint_roadmap.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <queue>
#include <sstream>
#include <utility>

namespace cellplan {

Eigen::VectorXd halton_point(long long k, int dims) {
  static constexpr int kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  Eigen::VectorXd x(dims);
  for (int d = 0; d < dims; ++d) {
    const int b = kPrimes[d % 16];
    double f = 1.0, r = 0.0;
    for (long long i = k; i > 0; i /= b) {
      f /= b;
      r += f * static_cast<double>(i % b);
    }
    x[d] = r;
  }
  return x;
}

namespace {

enum class State : unsigned char { kUnknown, kFree, kBlocked };

struct Edge {
  int a, b;
  double tau;
  State state = State::kUnknown;
};

}  // namespace

std::vector<JointPathProposal> roadmap_joint_paths(const Cell& cell, FeasibilityChecker& checker,
                                                  const std::vector<Eigen::VectorXd>& starts,
                                                  const std::vector<Eigen::VectorXd>& goals, const RoadmapOptions& options,
                                                  const Holding& holding) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto elapsed_ms = [&] { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); };
  const int A = std::max(1, options.alternatives);
  std::vector<JointPathProposal> out(static_cast<std::size_t>(A));
  if (starts.empty() || goals.empty()) {
    for (JointPathProposal& o : out) o.message = "the roadmap needs a start and a goal configuration";
    return out;
  }
  const int n = cell.group.dof();
  const Eigen::VectorXd inv_v = cell.planner.velocity_limits.cwiseInverse();
  Eigen::VectorXd lo(n), hi(n);
  for (int a = 0; a < n; ++a) {
    const double l = cell.group.limits.lower()[a], h = cell.group.limits.upper()[a];
    lo[a] = std::isfinite(l) ? l : -M_PI;  // continuous joints: one turn, as OMPL's bounds
    hi[a] = std::isfinite(h) ? h : M_PI;
  }
  // Nodes: the starts, the goals, then the Halton points (from k = 1: k = 0 is the
  // corner of the lower limits).
  std::vector<Eigen::VectorXd> q(starts);
  q.insert(q.end(), goals.begin(), goals.end());
  const int S = static_cast<int>(starts.size()), G = static_cast<int>(goals.size());
  for (int k = 1; k <= options.points; ++k) q.push_back(lo + halton_point(k, n).cwiseProduct(hi - lo));
  const int N = static_cast<int>(q.size());
  std::vector<State> node(static_cast<std::size_t>(N), State::kUnknown);
  std::fill(node.begin(), node.begin() + S + G, State::kFree);
  const auto tau = [&](int i, int j) {
    return (q[static_cast<std::size_t>(i)] - q[static_cast<std::size_t>(j)]).cwiseAbs().cwiseProduct(inv_v).maxCoeff();
  };
  // Each node joined to its k nearest roadmap points by τ, both ways, once; the starts
  // to the goals directly too.
  std::vector<Edge> edges;
  std::vector<std::vector<int>> incident(static_cast<std::size_t>(N));
  std::vector<std::vector<int>> linked(static_cast<std::size_t>(N));
  const auto link = [&](int i, int j) {
    auto& li = linked[static_cast<std::size_t>(std::min(i, j))];
    if (std::find(li.begin(), li.end(), std::max(i, j)) != li.end()) return;
    li.push_back(std::max(i, j));
    incident[static_cast<std::size_t>(i)].push_back(static_cast<int>(edges.size()));
    incident[static_cast<std::size_t>(j)].push_back(static_cast<int>(edges.size()));
    edges.push_back({i, j, tau(i, j)});
  };
  std::vector<std::pair<double, int>> near;
  for (int i = 0; i < N; ++i) {
    near.clear();
    for (int j = S + G; j < N; ++j) {
      if (j != i) near.emplace_back(tau(i, j), j);
    }
    const int k = std::min<int>(options.neighbours, static_cast<int>(near.size()));
    std::partial_sort(near.begin(), near.begin() + k, near.end());
    for (int m = 0; m < k; ++m) link(i, near[static_cast<std::size_t>(m)].second);
  }
  for (int s = 0; s < S; ++s) {
    for (int g = 0; g < G; ++g) link(s, S + g);
  }
  const double build_ms = elapsed_ms();
  // A lazy search per path: the τ-shortest path to any goal over what is not known to be
  // blocked; its unknown points, then its unknown motions are checked, and the first
  // blocked one is dropped. What is learnt carries over to the next path, which avoids
  // the interior points of those before.
  std::vector<double> dist(static_cast<std::size_t>(N));
  std::vector<int> via(static_cast<std::size_t>(N));  // the edge into the node
  std::vector<char> taken(static_cast<std::size_t>(N), 0);
  for (int slot = 0; slot < A; ++slot) {
    JointPathProposal& o = out[static_cast<std::size_t>(slot)];
    const double path_t0 = elapsed_ms();
    for (int round = 0; round < options.max_rounds && !o.solved; ++round) {
      std::fill(dist.begin(), dist.end(), HUGE_VAL);
      std::fill(via.begin(), via.end(), -1);
      using Item = std::pair<double, int>;
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;  // ties: the lower index
      for (int s = 0; s < S; ++s) {
        dist[static_cast<std::size_t>(s)] = 0;
        open.emplace(0.0, s);
      }
      int goal = -1;
      while (!open.empty()) {
        const auto [d, u] = open.top();
        open.pop();
        if (d > dist[static_cast<std::size_t>(u)]) continue;
        if (u >= S && u < S + G) {
          goal = u;
          break;
        }
        for (const int e : incident[static_cast<std::size_t>(u)]) {
          const Edge& edge = edges[static_cast<std::size_t>(e)];
          if (edge.state == State::kBlocked) continue;
          const int v = edge.a == u ? edge.b : edge.a;
          if (node[static_cast<std::size_t>(v)] == State::kBlocked || taken[static_cast<std::size_t>(v)]) continue;
          const double dv = d + edge.tau;
          if (dv < dist[static_cast<std::size_t>(v)]) {
            dist[static_cast<std::size_t>(v)] = dv;
            via[static_cast<std::size_t>(v)] = e;
            open.emplace(dv, v);
          }
        }
      }
      if (goal < 0) break;
      std::vector<int> path_nodes{goal}, path_edges;
      for (int v = goal; via[static_cast<std::size_t>(v)] >= 0;) {
        const Edge& edge = edges[static_cast<std::size_t>(via[static_cast<std::size_t>(v)])];
        path_edges.push_back(via[static_cast<std::size_t>(v)]);
        v = edge.a == v ? edge.b : edge.a;
        path_nodes.push_back(v);
      }
      std::reverse(path_nodes.begin(), path_nodes.end());
      std::reverse(path_edges.begin(), path_edges.end());
      bool blocked = false;
      for (const int v : path_nodes) {
        State& st = node[static_cast<std::size_t>(v)];
        if (st != State::kUnknown) continue;
        st = checker.check_configuration(q[static_cast<std::size_t>(v)], holding).collision ? State::kBlocked : State::kFree;
        blocked = blocked || st == State::kBlocked;
      }
      if (blocked) continue;
      for (const int e : path_edges) {
        Edge& edge = edges[static_cast<std::size_t>(e)];
        if (edge.state != State::kUnknown) continue;
        const bool free =
            checker.check_motion(q[static_cast<std::size_t>(edge.a)], q[static_cast<std::size_t>(edge.b)], holding).feasible;
        edge.state = free ? State::kFree : State::kBlocked;
        if (!free) {
          blocked = true;
          break;
        }
      }
      if (blocked) continue;
      for (const int v : path_nodes) o.waypoints.push_back(q[static_cast<std::size_t>(v)]);
      for (std::size_t i = 1; i < o.waypoints.size(); ++i) o.joint_length += (o.waypoints[i] - o.waypoints[i - 1]).norm();
      o.solved = true;
      for (std::size_t i = 1; i + 1 < path_nodes.size(); ++i) taken[static_cast<std::size_t>(path_nodes[i])] = 1;
    }
    o.planning_ms = elapsed_ms() - path_t0;
    if (!o.solved) {
      std::ostringstream msg;
      msg << "the joint-space roadmap (" << options.points << " points, " << options.neighbours
          << " neighbours each) holds no collision-free path";
      if (slot > 0) msg << " apart from the " << slot << " found";
      o.message = msg.str();
      break;  // and none that avoids more
    }
  }
  out.front().planning_ms += build_ms;  // building the roadmap counts to the first
  return out;
}

}  // namespace cellplan
