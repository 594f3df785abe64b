// The timed motion q(t) that every timing method delivers: piecewise polynomial in t.
// SOTOS's splines are quintic at most; the time-optimal parameterisation composed with
// its cubic path is of degree 6 (constant s̈ per grid interval) or 9 (constant s⃛,
// with jerk limits). Because every piece is a polynomial, the largest |q̇|, |q̈| and
// |q⃛| are found exactly (polynomial.h), never by sampling.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "cellplan/polynomial.h"

namespace cellplan {

/// Piece k (k = 0..M−1) spans [t_k, t_{k+1}]; joint a on it is Σ_i c(k, a, i) u^i with
/// u = t − t_k, i < order.
struct Trajectory {
  int dof = 0;
  int order = 6;          ///< coefficients per polynomial (degree + 1), ≤ kMaxPolynomialOrder
  std::vector<double> t;  ///< knot times t_0 = 0 .. t_M = T
  std::vector<double> coefficients;  ///< piece-major, then joint, `order` per joint

  int num_pieces() const { return static_cast<int>(t.size()) - 1; }
  double duration() const { return t.empty() ? 0.0 : t.back(); }
  const double* coeffs(int piece, int joint) const {
    return &coefficients[(static_cast<std::size_t>(piece) * static_cast<std::size_t>(dof) + static_cast<std::size_t>(joint)) *
                         static_cast<std::size_t>(order)];
  }
  double* coeffs(int piece, int joint) {
    return &coefficients[(static_cast<std::size_t>(piece) * static_cast<std::size_t>(dof) + static_cast<std::size_t>(joint)) *
                         static_cast<std::size_t>(order)];
  }
  /// The piece that holds time t (clamped to [0, T]).
  int piece_at(double time) const;
  /// q, q̇, q̈ at time t (clamped to [0, T]).
  void evaluate(double time, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const;
  /// q, q̇, q̈ and the jerk q⃛ at time t (clamped to [0, T]; the right-hand limit at knots).
  void evaluate(double time, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd, Eigen::VectorXd& qddd) const;
  /// The paper's OUTPUT: N samples per piece (t_k + i h_k / N, i < N) and T.
  std::vector<double> sample_times(int per_piece) const;
};

/// N samples per interval between consecutive `knots` (t_k + i h_k / N, i < N), then
/// the last knot. Zero-length intervals (merged knots) contribute nothing.
std::vector<double> sample_times_between(const std::vector<double>& knots, int per_interval);

/// The exact extrema of a trajectory, per joint, and where they occur.
struct DerivativeMaxima {
  Eigen::VectorXd velocity, acceleration, jerk;  ///< max |q̇^a|, |q̈^a|, |q⃛^a|
  std::vector<double> velocity_time, acceleration_time, jerk_time;
  /// q̈ jumps at some knot (then the jerk is unbounded there; `jerk` is the largest
  /// inside the pieces).
  bool acceleration_continuous = true;
};
DerivativeMaxima derivative_maxima(const Trajectory& trajectory);

/// The same motion c times slower: q_c(t) = q(t / c). Velocities scale by 1/c,
/// accelerations by 1/c², jerks by 1/c³ — exactly.
Trajectory slowed_down(const Trajectory& trajectory, double c);

}  // namespace cellplan
