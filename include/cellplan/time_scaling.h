// SOTOS: the time-optimal traversal of a configuration sequence (the paper's
// section 3).
//
// Initial time scale (3.1): t_{k+1} = t_k + max_a |q^a(k+1) − q^a(k)| / v^a_max.
// Each joint is a cubic spline through (t_k, q(k)) with zero end velocities (3.2);
// its moments M_k = q̈(t_k) solve the tridiagonal system (3.3) by the paper's forward
// and backward recursion. Where max |q̇^a| on interval k exceeds v^a_max (3.4), the
// interval is stretched, h_k := α h_k, and the splines are recomputed, until no
// interval violates. Quintic end pieces give zero end accelerations.
//
// The check is exact by default: on every piece q(t) is a polynomial, and the
// extrema of q̇ and q̈ are found from the real roots of their derivatives. The
// paper's Z-step search is an option for reproduction.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/trajectory.h"

namespace cellplan {

/// How the planned configuration sequence is timed, and with which limits. The method
/// is the time-optimal parameterisation (time_optimal.h) by default; SOTOS, the paper's
/// algorithm, is kept for the paper's cells. The SOTOS fields below apply to SOTOS only.
struct TimingOptions {
  enum class Method { kTopp, kSotos } method = Method::kTopp;
  std::optional<Eigen::VectorXd> acceleration_limits;  ///< a^a_max (both methods)
  std::optional<Eigen::VectorXd> jerk_limits;          ///< j^a_max (topp only)
  int output_samples = 10;    ///< N values per interval (the paper's OUTPUT)
  /// > 0: trajectory.csv at this constant period (s) instead; with topp the duration is
  /// rounded up to a whole number of periods so that the last sample is exactly at T.
  double output_period = 0.0;
  int grid_intervals = 0;     ///< topp: grid intervals along the path (0: automatic)
  // SOTOS:
  double stretch = 1.1;  ///< α > 1
  /// kFixed: h_k *= α (the paper); kExceedance: h_k *= the interval's own
  /// exceedance ratio α_k = max(v-ratio, √a-ratio) (at least 1 + 1e-6): the
  /// paper's "h_k := h_k·α_k", fewer iterations.
  enum class StretchRule { kFixed, kExceedance } rule = StretchRule::kFixed;
  /// kExact: extrema from polynomial roots; kSampled: the paper's Z-step search.
  enum class Check { kExact, kSampled } check = Check::kExact;
  int z_steps = 10;           ///< the paper's Z, for kSampled
  bool quintic_ends = true;   ///< zero end accelerations (the paper's P^5 pieces)
  /// false: the paper's mode — check only the cubic spline, even with quintic ends,
  /// so the delivered trajectory may exceed a limit in the end pieces.
  bool check_quintic = true;
  int max_iterations = 5000;  ///< then one uniform rescale guarantees the limits
};

/// What SOTOS tells beside the motion: how it was reached. A timed motion of either
/// method carries it (TimingResult::sotos).
struct SotosDetails {
  int stretch_iterations = 0;
  bool rescaled = false;  ///< the iteration cap was hit; a uniform rescale finished
};
struct TimeScalingResult {
  Trajectory trajectory;
  std::vector<double> initial_time_scale;  ///< (3.1)
  std::vector<double> knot_of_support_point;  ///< t of each input support point
  SotosDetails details;
  Eigen::VectorXd max_velocity;    ///< max |q̇^a| of the delivered trajectory (exact)
  Eigen::VectorXd max_acceleration;  ///< max |q̈^a|
  std::vector<std::string> notes;  ///< merged repeated configurations, single point, ...
};

/// SOTOS on the configurations of consecutive support points. Consecutive
/// identical configurations (h_k = 0) are merged into one knot (reported in
/// notes). Preconditions (asserted): v_max > 0, a_max > 0, α > 1.
TimeScalingResult time_scale(const std::vector<Eigen::VectorXd>& configurations,
                             const Eigen::VectorXd& velocity_limits, const TimingOptions& options);

/// (3.1) alone.
std::vector<double> initial_time_scale(const std::vector<Eigen::VectorXd>& configurations,
                                       const Eigen::VectorXd& velocity_limits);

/// Moments M_0..M_M of the clamped cubic spline through (t_k, y_k) with zero end
/// velocities, by the paper's recursion for (3.3).
std::vector<double> spline_moments(const std::vector<double>& t, const std::vector<double>& y);

/// max |p^(d)(u)| over u ∈ [0, h] for the quintic Σ c_i u^i (i ≤ 5), exactly:
/// at the ends and at the real roots of p^(d+1) (polynomial_max_abs of order 6).
double max_abs_derivative(const double* c, double h, int d);

}  // namespace cellplan
