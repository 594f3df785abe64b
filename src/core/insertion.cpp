#include "cellplan/insertion.h"

#include <cmath>

#include "cellplan/curve_deviation.h"
#include "cellplan/elmo.h"
#include "cellplan/random.h"

namespace cellplan {

bool deviation_insertion_enabled(const PlannerOptions& options) {
  return std::isfinite(options.max_deviation) || std::isfinite(options.max_orientation_deviation);
}

InsertedPoint inserted_point(const PlanningProblem& problem, const std::vector<SupportPointResult>& points, int k,
                             int number, FeasibilityChecker* checker) {
  const Cell& cell = problem.cell;
  const SupportPoint& a = points[static_cast<std::size_t>(k)].point;
  const SupportPoint& b = points[static_cast<std::size_t>(k + 1)].point;
  SupportPoint mid;
  mid.lambda = 0.5 * (a.lambda + b.lambda);
  mid.target = curve_target(cell, a, b, 0.5);
  if (traced_between(a, b)) {
    mid.trace_q = 0.5 * (*a.trace_q + *b.trace_q);
    Pose X = Pose::Identity();
    X.translation() = mid.target.p_WT;
    if (mid.target.R_WT) X.linear() = *mid.target.R_WT;
    mid.point = task_point_of(cell.coordinates, cell.orientation, X);
    mid.curve = CurveKind::kTraced;  // on the trace
  } else {
    mid.point = interpolate(a.point, b.point, 0.5);
  }
  mid.inserted = true;
  mid.carrying = a.carrying;  // the part stays in the hand between a and b
  mid.label = "I" + std::to_string(number);
  std::vector<Eigen::VectorXd> seeds;  // continuation from both neighbours
  for (int n : {k, k + 1}) {
    for (const Configuration& c : points[static_cast<std::size_t>(n)].ik.configurations) seeds.push_back(c.q);
  }
  InsertedPoint r{solve_support_point(problem, mid, seeds, seed_stream::inserted_point(number)), 0};
  r.node_checks = check_nodes(cell, r.point, checker);
  return r;
}

}  // namespace cellplan
