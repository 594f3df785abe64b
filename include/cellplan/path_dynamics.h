// Drive torques along a geometric path q(s). With q̇ = q'(s) ṡ and q̈ = q'(s) s̈ + q''(s) ṡ²,
// the equations of motion (4.1) become affine in (s̈, ṡ²):
//   τ(s) = a(s) s̈ + b(s) ṡ² + g(s),
//   a = M(q) q',   b = M(q) q'' + c(q, q'),   g = the gravity torques,
// with c(q, q̇) the Coriolis and centrifugal torques (Γ_abc q̇^b q̇^c of (4.2)). That is the
// form a time-optimal parameterisation needs: at fixed s a torque limit is a linear
// constraint on (s̈, ṡ²).
//
// For limits that hold between grid points, not only at them, path_dynamics_bounds
// encloses a, b and g over a whole stretch of the path: RNEA in midpoint-radius interval
// arithmetic over boxes of q, q' and q''. The enclosure is rigorous in exact arithmetic;
// floating-point rounding is far below the 1e-9 relative tolerance the timing certifies.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "cellplan/dynamics.h"
#include "cellplan/robot_model.h"

namespace cellplan {

/// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0, hi = 0.0;
  double mid() const { return 0.5 * (lo + hi); }
  double radius() const { return 0.5 * (hi - lo); }
  bool contains(double x) const { return lo <= x && x <= hi; }
};

/// Enclosures of a, b, g per group joint, valid for every q ∈ q_box, q' ∈ dq_box,
/// q'' ∈ ddq_box (group coordinates; each box one Interval per joint).
struct PathDynamicsBounds {
  std::vector<Interval> a, b, g;
};
PathDynamicsBounds path_dynamics_bounds(const RobotModel& model, const PlanningGroup& group,
                                        const std::vector<Interval>& q_box, const std::vector<Interval>& dq_box,
                                        const std::vector<Interval>& ddq_box, const Eigen::Vector3d& gravity);

}  // namespace cellplan
