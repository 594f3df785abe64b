#include "cellplan/elmo.h"

#include "cellplan/holding.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Geometry>

#include "cellplan/parallel.h"
#include "cellplan/random.h"

namespace cellplan {

IkResult free_axis_ik(const Cell& cell, const IkOptions& ik, const PoseTarget& target,
                      const std::vector<Eigen::VectorXd>& seeds, Rng& rng) {
  if (cell.free_axis_angles.empty() || !target.R_WT) {
    return cell.ik_solver->solve(cell.robot, cell.group, target, ik, seeds, rng);
  }
  // The configuration manifold along the free rotation about the tool's z axis, sampled.
  IkResult all;
  all.best_residual = HUGE_VAL;
  for (double angle : cell.free_axis_angles) {
    PoseTarget t = target;
    t.R_WT = *target.R_WT * Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    IkResult r = cell.ik_solver->solve(cell.robot, cell.group, t, ik, seeds, rng);
    all.local_searches += r.local_searches;
    all.iterations += r.iterations;
    if (r.best_residual < all.best_residual) {
      all.best_residual = r.best_residual;
      all.best_q = r.best_q;
    }
    for (Configuration& c : r.configurations) {
      bool dup = false;
      for (const Configuration& d : all.configurations) dup |= (c.q - d.q).cwiseAbs().maxCoeff() < ik.duplicate_tolerance;
      if (!dup) all.configurations.push_back(std::move(c));
    }
  }
  return all;
}

SupportPointResult solve_support_point(const PlanningProblem& problem, const SupportPoint& point,
                                       const std::vector<Eigen::VectorXd>& seeds, std::uint64_t stream) {
  const Cell& cell = problem.cell;
  SupportPointResult r;
  r.point = point;
  if (point.pinned_q) {  // its pose is the configuration's own (FK of it)
    Configuration c;
    c.q = *point.pinned_q;
    r.ik.configurations.push_back(c);
    r.ik.best_q = c.q;
    return r;
  }
  Rng rng(derive_seed(problem.planner.seed, stream));
  r.ik = free_axis_ik(cell, problem.planner.ik, point.target, seeds, rng);
  if (r.ik.configurations.empty()) {
    r.diagnosis = diagnose_unreachable(cell.robot, cell.group, point.target, problem.planner.ik, r.ik, rng);
  }
  return r;
}

namespace {

/// Whether a point's solutions do not depend on the previous point's: without
/// continuation, or when the analytic solver answers every point (it takes no seeds).
bool points_independent(const PlanningProblem& problem) {
  if (!problem.planner.continuation) return true;
  return std::all_of(problem.support_points.begin(), problem.support_points.end(), [&](const SupportPoint& p) {
    return problem.cell.ik_solver->closed_form_for(p.target, problem.planner.ik);
  });
}

}  // namespace

std::vector<SupportPointResult> elmo(const PlanningProblem& problem) {
  const std::vector<SupportPoint>& points = problem.support_points;
  const std::size_t m = points.size();
  if (points_independent(problem)) {
    // Each point from its own random stream: the same result on any number of threads.
    std::vector<SupportPointResult> out(m);
    parallel_for(m, worker_threads(problem.planner.threads), [&](std::size_t begin, std::size_t end, int) {
      for (std::size_t k = begin; k < end; ++k) {
        check_time_budget(problem.planner, "elmo");
        out[k] = solve_support_point(problem, points[k], {}, seed_stream::support_point(k));
      }
    });
    return out;
  }
  std::vector<SupportPointResult> out;
  out.reserve(m);
  std::vector<Eigen::VectorXd> seeds;
  for (std::size_t k = 0; k < m; ++k) {
    check_time_budget(problem.planner, "elmo");
    out.push_back(solve_support_point(problem, points[k], seeds, seed_stream::support_point(k)));
    if (problem.planner.continuation) {
      seeds.clear();
      for (const Configuration& c : out.back().ik.configurations) seeds.push_back(c.q);
    }
  }
  return out;
}

namespace {

/// Group coordinates whose joint turns (revolute or continuous): q and q + 2π put the
/// links in the same place.
std::vector<bool> rotary_coordinates(const Cell& cell) {
  std::vector<bool> rotary;
  for (int a = 0; a < cell.group.dof(); ++a) rotary.push_back(rotary_coordinate(cell.robot, cell.group, a));
  return rotary;
}

/// Same placement of every link: equal, or a whole number of turns apart on rotary joints.
bool same_placement(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const std::vector<bool>& rotary) {
  for (int i = 0; i < a.size(); ++i) {
    const double d = a[i] - b[i];
    if (d == 0) continue;
    if (!rotary[static_cast<std::size_t>(i)] || std::abs(std::remainder(d, 2 * M_PI)) > 1e-12) return false;
  }
  return true;
}

}  // namespace

long long check_nodes(const Cell& cell, SupportPointResult& r, FeasibilityChecker* checker) {
  r.contacts.clear();
  if (!checker) return 0;
  const std::vector<bool> rotary = rotary_coordinates(cell);
  long long checks = 0;
  const auto& cs = r.ik.configurations;
  const Holding holding = node_holding(r.point);
  // A 2π copy reuses the check of the first configuration with its placement. Only the
  // configurations checked so far can be that first one, and each one's rotary
  // coordinates are wrapped once: a cheap test (within 1e-9, or of 2π across the wrap)
  // leaves same_placement to decide on the few that pass. Linear in the copies, not
  // quadratic in all configurations (a free tool axis sampled finely has 10⁴ per point).
  std::vector<Eigen::VectorXd> wrapped;
  std::vector<std::size_t> checked;
  auto may_match = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    for (Eigen::Index k = 0; k < a.size(); ++k) {
      const double d = std::abs(a[k] - b[k]);
      if (d == 0) continue;
      if (!rotary[static_cast<std::size_t>(k)] || (d > 1e-9 && d < 2 * M_PI - 1e-9)) return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < cs.size(); ++i) {
    Eigen::VectorXd w = cs[i].q;
    for (Eigen::Index k = 0; k < w.size(); ++k) {
      if (rotary[static_cast<std::size_t>(k)]) w[k] = std::remainder(w[k], 2 * M_PI);
    }
    std::size_t same = i;
    for (std::size_t c = 0; c < checked.size() && same == i; ++c) {
      if (may_match(wrapped[c], w) && same_placement(cs[checked[c]].q, cs[i].q, rotary)) same = checked[c];
    }
    if (same < i) {
      r.contacts.push_back(r.contacts[same]);
      continue;
    }
    r.contacts.push_back(checker->check_configuration(cs[i].q, holding));
    wrapped.push_back(std::move(w));
    checked.push_back(i);
    ++checks;
  }
  return checks;
}

long long check_all_nodes(const PlanningProblem& problem, std::vector<SupportPointResult>& points,
                          FeasibilityChecker* checker) {
  if (!checker) {
    for (SupportPointResult& p : points) p.contacts.clear();
    return 0;
  }
  const int threads = std::min<int>(worker_threads(problem.planner.threads), static_cast<int>(points.size()));
  std::vector<std::unique_ptr<FeasibilityChecker>> forks;
  for (int t = 1; t < threads; ++t) {
    forks.push_back(checker->fork());
    if (!forks.back()) {
      forks.clear();
      break;
    }
  }
  std::vector<long long> checks(forks.size() + 1, 0);
  parallel_for(points.size(), static_cast<int>(forks.size()) + 1, [&](std::size_t begin, std::size_t end, int worker) {
    FeasibilityChecker* mine = worker == 0 ? checker : forks[static_cast<std::size_t>(worker - 1)].get();
    for (std::size_t k = begin; k < end; ++k) {
      check_time_budget(problem.planner, "node checks");
      checks[static_cast<std::size_t>(worker)] += check_nodes(problem.cell, points[k], mine);
    }
  });
  for (const auto& f : forks) checker->absorb(*f);
  long long total = 0;
  for (long long c : checks) total += c;
  return total;
}

std::optional<int> start_configuration(const std::optional<Eigen::VectorXd>& start, const SupportPointResult& first) {
  if (!start) return std::nullopt;
  int best = -1;
  double best_d = HUGE_VAL;
  for (std::size_t j = 0; j < first.ik.configurations.size(); ++j) {
    const double d = (first.ik.configurations[j].q - *start).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(j);
    }
  }
  return best;
}

}  // namespace cellplan
