// Stages side by side with their peers, in one process (docs/benchmarks.md):
//   - MINPATH (min_path) against a plain flat-array Bellman DP over the same ladder graph
//     (M = 1000 support points × S = 8 configurations × n = 6 joints), same answer;
//   - OPW inverse kinematics of the KR 6 (all 8 branches, 10⁴ poses) against
//     opw_kinematics (Jmeyer1292/opw_kinematics, header-only, built from its public
//     source outside this repository when CELLPLAN_OPW_KINEMATICS_INCLUDE is set),
//     checking that both return the same solution sets.
// Each round times every contender once, in rotated order, by the thread's CPU time
// (not wall time: the machine is shared); a batch of calls per sample for the
// sub-microsecond ones. Prints JSON: per contender the median per call, and the median
// and range of the per-round ratios.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "cellplan/configuration_graph.h"
#include "cellplan/json.h"
#include "cellplan/opw_kinematics.h"
#include "cellplan/random.h"

#ifdef CELLPLAN_WITH_OPW_KINEMATICS
#include <opw_kinematics/opw_kinematics.h>
#endif

namespace {

using namespace cellplan;

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Contender {
  std::string name;
  std::function<double()> run;  ///< one batch; returns a checksum (keeps the work alive)
  double calls_per_batch;
  std::vector<double> seconds;
};

/// Rounds of every contender once, the order rotated each round.
void race(std::vector<Contender>& cs, int rounds) {
  volatile double sink = 0;
  for (Contender& c : cs) sink = sink + c.run();  // warm-up
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t k = 0; k < cs.size(); ++k) {
      Contender& c = cs[(k + static_cast<std::size_t>(r)) % cs.size()];
      const double t0 = cpu_seconds();
      sink = sink + c.run();
      c.seconds.push_back(cpu_seconds() - t0);
    }
  }
}

Json report(const std::vector<Contender>& cs, const std::string& unit, double scale) {
  Json j = Json::object();
  for (const Contender& c : cs) {
    std::vector<double> per_call;
    for (double s : c.seconds) per_call.push_back(s / c.calls_per_batch * scale);
    Json e = Json::object();
    e["median_" + unit] = median(per_call);
    e["min_" + unit] = *std::min_element(per_call.begin(), per_call.end());
    e["max_" + unit] = *std::max_element(per_call.begin(), per_call.end());
    if (&c != &cs.front()) {  // ratio: cellplan (first) time / this contender's time, per round
      std::vector<double> ratio;
      for (std::size_t r = 0; r < c.seconds.size(); ++r) ratio.push_back(cs.front().seconds[r] / c.seconds[r]);
      e["cellplan_over_this_median"] = median(ratio);
      e["cellplan_over_this_min"] = *std::min_element(ratio.begin(), ratio.end());
      e["cellplan_over_this_max"] = *std::max_element(ratio.begin(), ratio.end());
    }
    j[c.name] = e;
  }
  return j;
}

// ---- MINPATH against a plain DP -----------------------------------------------------------

/// The textbook DP: P(k+1, m) = min_j P(k, j) + max_a |q_m^a − q_j^a| / v^a, flat arrays.
double plain_dp(int M, int S, int n, const std::vector<double>& q, const std::vector<double>& inv_v, std::vector<double>& P,
                std::vector<int>& h, std::vector<int>& seq) {
  P.assign(static_cast<std::size_t>(M * S), 0.0);
  h.assign(static_cast<std::size_t>(M * S), -1);
  for (int k = 1; k < M; ++k) {
    for (int m = 0; m < S; ++m) {
      const double* qm = &q[static_cast<std::size_t>((k * S + m) * n)];
      double best = std::numeric_limits<double>::infinity();
      int arg = -1;
      for (int j = 0; j < S; ++j) {
        const double* qj = &q[static_cast<std::size_t>(((k - 1) * S + j) * n)];
        double e = 0;
        for (int a = 0; a < n; ++a) e = std::max(e, std::abs(qm[a] - qj[a]) * inv_v[static_cast<std::size_t>(a)]);
        const double c = P[static_cast<std::size_t>((k - 1) * S + j)] + e;
        if (c < best) best = c, arg = j;
      }
      P[static_cast<std::size_t>(k * S + m)] = best;
      h[static_cast<std::size_t>(k * S + m)] = arg;
    }
  }
  int arg = 0;
  for (int j = 1; j < S; ++j) {
    if (P[static_cast<std::size_t>((M - 1) * S + j)] < P[static_cast<std::size_t>((M - 1) * S + arg)]) arg = j;
  }
  seq.assign(static_cast<std::size_t>(M), 0);
  seq[static_cast<std::size_t>(M - 1)] = arg;
  for (int k = M - 1; k > 0; --k) seq[static_cast<std::size_t>(k - 1)] = h[static_cast<std::size_t>(k * S + seq[static_cast<std::size_t>(k)])];
  return P[static_cast<std::size_t>((M - 1) * S + arg)];
}

Json compare_dp(int rounds) {
  constexpr int M = 1000, S = 8, n = 6;
  Rng rng(5);
  std::vector<std::vector<Eigen::VectorXd>> layers(M);
  std::vector<double> flat;
  for (auto& layer : layers) {
    for (int j = 0; j < S; ++j) {
      Eigen::VectorXd q(n);
      for (int a = 0; a < n; ++a) q[a] = rng.uniform(-3, 3);
      layer.push_back(q);
      for (int a = 0; a < n; ++a) flat.push_back(q[a]);
    }
  }
  const Eigen::VectorXd v = (Eigen::VectorXd(n) << 3.8, 3.5, 4.4, 6.3, 6.3, 9.6).finished();
  std::vector<double> inv_v(n);
  for (int a = 0; a < n; ++a) inv_v[static_cast<std::size_t>(a)] = 1.0 / v[a];
  const ConfigurationGraph g = make_configuration_graph(n, layers);
  const EdgeMetric metric = make_edge_metric(Metric::kTime, v, Eigen::VectorXd::Ones(n));
  MinPathData data;
  std::vector<double> P;
  std::vector<int> h, seq;
  // The same answer, or the comparison means nothing.
  const MinPathResult ours = min_path(g, metric, std::nullopt, data);
  const double plain = plain_dp(M, S, n, flat, inv_v, P, h, seq);
  if (std::abs(ours.cost - plain) > 1e-9 * plain || ours.sequence != seq) {
    std::cerr << "peer_compare: MINPATH and the plain DP disagree\n";
    std::exit(1);
  }
  constexpr int kBatch = 20;
  std::vector<Contender> cs = {
      {"cellplan_min_path", [&] { double s = 0; for (int i = 0; i < kBatch; ++i) s += min_path(g, metric, std::nullopt, data).cost; return s; }, kBatch, {}},
      {"plain_flat_array_dp", [&] { double s = 0; for (int i = 0; i < kBatch; ++i) s += plain_dp(M, S, n, flat, inv_v, P, h, seq); return s; }, kBatch, {}},
  };
  race(cs, rounds);
  Json j = report(cs, "ms", 1e3);
  j["graph"] = "M = 1000 x S = 8 x n = 6, tau metric";
  return j;
}

// ---- OPW against opw_kinematics ----------------------------------------------------------

OpwParameters kr6() {
  OpwParameters p;
  p.a1 = 0.025, p.a2 = -0.035, p.b = 0, p.c1 = 0.400, p.c2 = 0.315, p.c3 = 0.365, p.c4 = 0.080;
  p.offsets = {0, -M_PI / 2, 0, 0, 0, 0};
  p.signs = {-1, 1, 1, -1, 1, -1};
  return p;
}

Json compare_opw(int rounds) {
  const OpwParameters p = kr6();
  Rng rng(17);
  std::vector<Pose> poses;
  for (int i = 0; i < 10000; ++i) {
    double q[6];
    for (double& x : q) x = rng.uniform(-2.5, 2.5);
    poses.push_back(opw_forward(p, q));
  }
  std::vector<Contender> cs;
  cs.push_back({"cellplan_opw_inverse", [&] {
                  double s = 0;
                  for (const Pose& X : poses) s += opw_inverse(p, X)[7].q[5];
                  return s;
                }, static_cast<double>(poses.size()), {}});
  Json j = Json::object();
#ifdef CELLPLAN_WITH_OPW_KINEMATICS
  opw_kinematics::Parameters<double> o;
  o.a1 = p.a1, o.a2 = p.a2, o.b = p.b, o.c1 = p.c1, o.c2 = p.c2, o.c3 = p.c3, o.c4 = p.c4;
  for (int i = 0; i < 6; ++i) {
    o.offsets[static_cast<std::size_t>(i)] = p.offsets[static_cast<std::size_t>(i)];
    o.sign_corrections[static_cast<std::size_t>(i)] = static_cast<signed char>(p.signs[static_cast<std::size_t>(i)]);
  }
  std::vector<opw_kinematics::Transform<double>> tposes;
  for (const Pose& X : poses) {
    opw_kinematics::Transform<double> T = opw_kinematics::Transform<double>::Identity();
    T.linear() = X.linear();
    T.translation() = X.translation();
    tposes.push_back(T);
  }
  // The same solution sets: every valid solution of each matched by one of the other.
  long long ours = 0, theirs = 0, unmatched = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto a = opw_inverse(p, poses[i]);
    const auto b = opw_kinematics::inverse(o, tposes[i]);
    auto same = [](const double* x, const double* y) {
      for (int k = 0; k < 6; ++k) {
        if (std::abs(std::remainder(x[k] - y[k], 2 * M_PI)) > 1e-9) return false;
      }
      return true;
    };
    std::vector<const double*> va, vb;
    for (const auto& s : a) if (s.valid) va.push_back(s.q.data());
    for (const auto& s : b) if (std::all_of(s.begin(), s.end(), [](double x) { return std::isfinite(x); })) vb.push_back(s.data());
    ours += static_cast<long long>(va.size());
    theirs += static_cast<long long>(vb.size());
    for (const double* x : va) unmatched += std::none_of(vb.begin(), vb.end(), [&](const double* y) { return same(x, y); });
    for (const double* y : vb) unmatched += std::none_of(va.begin(), va.end(), [&](const double* x) { return same(x, y); });
  }
  j["solutions_cellplan"] = ours;
  j["solutions_opw_kinematics"] = theirs;
  j["solutions_unmatched"] = unmatched;
  cs.push_back({"opw_kinematics_inverse", [&] {
                  double s = 0;
                  for (const auto& T : tposes) s += opw_kinematics::inverse(o, T)[7][5];
                  return s;
                }, static_cast<double>(tposes.size()), {}});
#else
  j["opw_kinematics"] = "not built (configure with -DCELLPLAN_OPW_KINEMATICS_INCLUDE=<its include folder>)";
#endif
  race(cs, rounds);
  const Json r = report(cs, "us", 1e6);
  j["timing"] = r;
  j["poses"] = static_cast<int>(poses.size());
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(3, std::atoi(argv[1])) : 15;
  Json out = Json::object();
  out["rounds"] = rounds;
  out["clock"] = "thread CPU time";
  out["minpath"] = compare_dp(rounds);
  out["opw"] = compare_opw(rounds);
  std::cout << cellplan::dump_json(out) << "\n";
  return 0;
}
