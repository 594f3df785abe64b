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

namespace cellplan {

struct TimingOptions {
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
  std::optional<Eigen::VectorXd> acceleration_limits;  ///< a^a_max, checked like velocity
  int max_iterations = 5000;  ///< then one uniform rescale guarantees the limits
  int output_samples = 10;    ///< N values per interval (the paper's OUTPUT)
};

/// The piecewise-polynomial motion q(t). Piece k (k = 0..M−1) spans
/// [t_k, t_{k+1}]; joint a on it is Σ_i c(k, a, i) u^i with u = t − t_k, i ≤ 5.
struct Trajectory {
  int dof = 0;
  std::vector<double> t;  ///< knot times t_0 = 0 .. t_M = T
  std::vector<double> coefficients;  ///< piece-major, then joint, 6 per joint

  int num_pieces() const { return static_cast<int>(t.size()) - 1; }
  double duration() const { return t.empty() ? 0.0 : t.back(); }
  const double* coeffs(int piece, int joint) const { return &coefficients[(static_cast<std::size_t>(piece) * dof + joint) * 6]; }
  /// q, q̇, q̈ at time t (clamped to [0, T]).
  void evaluate(double time, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const;
  /// The paper's OUTPUT: N samples per piece (t_k + i h_k / N, i < N) and T.
  std::vector<double> sample_times(int per_piece) const;
};

struct TimeScalingResult {
  Trajectory trajectory;
  std::vector<double> initial_time_scale;  ///< (3.1)
  std::vector<double> knot_of_support_point;  ///< t of each input support point
  int stretch_iterations = 0;
  bool rescaled = false;           ///< the iteration cap was hit; a uniform rescale finished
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

/// max |p^(d)(u)| over u ∈ [0, h] for the polynomial Σ c_i u^i (i ≤ 5), exactly:
/// at the ends and at the real roots of p^(d+1).
double max_abs_derivative(const double* c, double h, int d);

}  // namespace cellplan
