#include "cellplan/time_scaling.h"

#include "cellplan/polynomial.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace cellplan {
namespace detail {
namespace {

double horner(const double* c, int degree, double u) { return polynomial_value(c, degree + 1, u); }

/// Polynomial coefficients (in u = t − t_k) of the cubic piece of (3.3) on
/// [t_k, t_k + h] from the knot values and moments.
void cubic_piece(double q0, double q1, double M0, double M1, double h, double inv_h, double* c) {
  c[0] = q0;
  c[1] = (q1 - q0) * inv_h - h * (2 * M0 + M1) * (1.0 / 6);
  c[2] = M0 * 0.5;
  c[3] = (M1 - M0) * (1.0 / 6) * inv_h;
  c[4] = 0;
  c[5] = 0;
}

/// The paper's quintic end pieces: P^5 = P^3 − A u²(h−u)³/(2h³) on the first piece
/// (A = M_0) and P^3 − B (h−u)² u³/(2h³) on the last (B = M_M).
void add_quintic_start(double A, double h, double* c) {
  c[2] += -A / 2;
  c[3] += 3 * A / (2 * h);
  c[4] += -3 * A / (2 * h * h);
  c[5] += A / (2 * h * h * h);
}
void add_quintic_end(double B, double h, double* c) {
  c[3] += -B / (2 * h);
  c[4] += B / (h * h);
  c[5] += -B / (2 * h * h * h);
}

double sampled_max_abs_derivative(const double* c, double h, int d, int z) {
  double dc[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i <= 5; ++i) dc[i] = c[i];
  for (int k = 0; k < d; ++k) {
    for (int i = 0; i < 5; ++i) dc[i] = (i + 1) * dc[i + 1];
    dc[5] = 0;
  }
  double m = 0;
  for (int i = 0; i <= z; ++i) m = std::max(m, std::abs(horner(dc, 5, h * i / z)));
  return m;
}

}  // namespace
}  // namespace detail

double max_abs_derivative(const double* c, double h, int d) { return polynomial_max_abs(c, 6, h, d); }

std::vector<double> initial_time_scale(const std::vector<Eigen::VectorXd>& q,
                                       const Eigen::VectorXd& v) {
  std::vector<double> t(q.size(), 0.0);
  for (std::size_t k = 1; k < q.size(); ++k) {
    t[k] = t[k - 1] + ((q[k] - q[k - 1]).cwiseAbs().cwiseQuotient(v)).maxCoeff();
  }
  return t;
}

namespace detail {
namespace {

/// The joint-independent part of the paper's recursion for (3.3): μ_k, λ_k, 1/h_k
/// and the forward factors a_k = −λ_k/(2 + μ_k a_{k−1}) depend on the time scale
/// only, so they are computed once per time scale and shared by all joints.
struct SplineFactors {
  std::vector<double> mu, inv_h, six_over_sum, a, inv_den;

  void compute(const std::vector<double>& t) {
    const int M = static_cast<int>(t.size()) - 1;
    const auto size = static_cast<std::size_t>(M + 1);
    mu.resize(size);
    inv_h.resize(size);
    six_over_sum.resize(size);
    a.resize(size);
    inv_den.resize(size);
    for (int k = 1; k <= M; ++k) inv_h[static_cast<std::size_t>(k)] = 1.0 / (t[static_cast<std::size_t>(k)] - t[static_cast<std::size_t>(k - 1)]);
    double a_prev = 0;  // a_{-1} = 0
    for (int k = 0; k <= M; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      double lambda;
      if (k == 0) {
        lambda = 1;
        mu[kk] = 0;
      } else if (k == M) {
        lambda = 0;  // the paper sets λ_M = 0, so a_M = 0
        mu[kk] = 1;
      } else {
        const double hk = t[kk] - t[kk - 1], hk1 = t[kk + 1] - t[kk];
        mu[kk] = hk / (hk + hk1);
        lambda = 1 - mu[kk];
        six_over_sum[kk] = 6.0 / (hk + hk1);
      }
      inv_den[kk] = 1.0 / (2 + mu[kk] * a_prev);
      a[kk] = -lambda * inv_den[kk];
      a_prev = a[kk];
    }
  }

  /// Backward part for one joint: b_k = (d_k − μ_k b_{k−1}) / (2 + μ_k a_{k−1}),
  /// M_M = b_M, M_k = a_k M_{k+1} + b_k.
  void moments(const std::vector<double>& y, std::vector<double>& b, std::vector<double>& Mk) const {
    const int M = static_cast<int>(y.size()) - 1;
    b.resize(y.size());
    Mk.resize(y.size());
    double b_prev = 0;  // b_{-1} = 0
    for (int k = 0; k <= M; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      double d;
      if (k == 0) {
        d = 6 * (y[1] - y[0]) * inv_h[1] * inv_h[1];
      } else if (k == M) {
        d = 6 * (y[kk - 1] - y[kk]) * inv_h[kk] * inv_h[kk];
      } else {
        d = ((y[kk + 1] - y[kk]) * inv_h[kk + 1] - (y[kk] - y[kk - 1]) * inv_h[kk]) * six_over_sum[kk];
      }
      b[kk] = (d - mu[kk] * b_prev) * inv_den[kk];
      b_prev = b[kk];
    }
    Mk[static_cast<std::size_t>(M)] = b[static_cast<std::size_t>(M)];
    for (int k = M - 1; k >= 0; --k) {
      const auto kk = static_cast<std::size_t>(k);
      Mk[kk] = a[kk] * Mk[kk + 1] + b[kk];
    }
  }
};

}  // namespace
}  // namespace detail

std::vector<double> spline_moments(const std::vector<double>& t, const std::vector<double>& y) {
  assert(t.size() >= 2 && t.size() == y.size());
  detail::SplineFactors f;
  f.compute(t);
  std::vector<double> b, Mk;
  f.moments(y, b, Mk);
  return Mk;
}

namespace {

/// Per piece the largest ratios max|q̇^a|/v^a_max and max|q̈^a|/a^a_max over the joints.
struct PieceRatios {
  std::vector<double> velocity, acceleration;
  double worst(std::size_t k) const { return std::max(velocity[k], acceleration[k]); }
};

/// Knot values per joint, contiguous (the spline is solved joint by joint).
std::vector<std::vector<double>> per_joint(const std::vector<Eigen::VectorXd>& q, int n) {
  std::vector<std::vector<double>> y(static_cast<std::size_t>(n), std::vector<double>(q.size()));
  for (std::size_t k = 0; k < q.size(); ++k) {
    for (int a = 0; a < n; ++a) y[static_cast<std::size_t>(a)][k] = q[k][a];
  }
  return y;
}

/// max |ṗ| of a cubic piece (c0..c3) on [0, h]: ends and the vertex of the quadratic.
inline double cubic_peak_velocity(const double* c, double h) {
  double m = std::max(std::abs(c[1]), std::abs(c[1] + h * (2 * c[2] + 3 * c[3] * h)));
  if (c[3] != 0.0) {
    const double u = -c[2] / (3 * c[3]);
    if (u > 0 && u < h) m = std::max(m, std::abs(c[1] + u * (2 * c[2] + 3 * c[3] * u)));
  }
  return m;
}

/// Splines through the knots at times t; checks each piece as the options say.
/// With traj != nullptr also stores the delivered polynomials.
PieceRatios build_and_check(const std::vector<std::vector<double>>& y, const std::vector<double>& t,
                            const Eigen::VectorXd& v, const TimingOptions& opt, Trajectory* traj) {
  const int n = static_cast<int>(v.size());
  const int pieces = static_cast<int>(t.size()) - 1;
  if (traj) {
    traj->dof = n;
    traj->t = t;
    traj->coefficients.assign(static_cast<std::size_t>(pieces) * n * 6, 0.0);
  }
  PieceRatios ratio;
  ratio.velocity.assign(static_cast<std::size_t>(pieces), 0.0);
  ratio.acceleration.assign(static_cast<std::size_t>(pieces), 0.0);
  thread_local detail::SplineFactors factors;
  thread_local std::vector<double> sb, Mk;
  factors.compute(t);
  const bool exact = opt.check == TimingOptions::Check::kExact;
  for (int a = 0; a < n; ++a) {
    const std::vector<double>& ya = y[static_cast<std::size_t>(a)];
    factors.moments(ya, sb, Mk);
    const double inv_v = 1.0 / v[a];
    for (int k = 0; k < pieces; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double h = t[kk + 1] - t[kk];
      double cubic[6], c[6];
      detail::cubic_piece(ya[kk], ya[kk + 1], Mk[kk], Mk[kk + 1], h, factors.inv_h[kk + 1], cubic);
      std::copy(cubic, cubic + 6, c);
      const bool quintic = opt.quintic_ends && (k == 0 || k == pieces - 1);
      if (opt.quintic_ends && k == 0) detail::add_quintic_start(Mk.front(), h, c);
      if (opt.quintic_ends && k == pieces - 1) detail::add_quintic_end(Mk.back(), h, c);
      if (traj) std::copy(c, c + 6, &traj->coefficients[(kk * static_cast<std::size_t>(n) + static_cast<std::size_t>(a)) * 6]);
      const bool check_cubic = !quintic || !opt.check_quintic;
      const double* checked = check_cubic ? cubic : c;
      double peak_v;
      if (!exact) peak_v = detail::sampled_max_abs_derivative(checked, h, 1, opt.z_steps);
      else if (check_cubic) peak_v = cubic_peak_velocity(cubic, h);
      else peak_v = max_abs_derivative(checked, h, 1);
      ratio.velocity[kk] = std::max(ratio.velocity[kk], peak_v * inv_v);
      if (opt.acceleration_limits) {
        // The cubic's q̈ is linear: its peak is at an end.
        const double peak_a = !exact ? detail::sampled_max_abs_derivative(checked, h, 2, opt.z_steps)
                              : check_cubic ? std::max(std::abs(Mk[kk]), std::abs(Mk[kk + 1]))
                                            : max_abs_derivative(checked, h, 2);
        ratio.acceleration[kk] = std::max(ratio.acceleration[kk], peak_a / (*opt.acceleration_limits)[a]);
      }
    }
  }
  return ratio;
}

}  // namespace

TimeScalingResult time_scale(const std::vector<Eigen::VectorXd>& configurations,
                             const Eigen::VectorXd& v, const TimingOptions& opt) {
  assert(opt.stretch > 1.0);
  assert((v.array() > 0).all());
  TimeScalingResult res;
  const int n = static_cast<int>(v.size());
  res.max_velocity = Eigen::VectorXd::Zero(n);
  res.max_acceleration = Eigen::VectorXd::Zero(n);
  res.initial_time_scale = initial_time_scale(configurations, v);

  // Merge consecutive identical configurations: a spline cannot pass one point
  // twice in zero time, and the robot does not move there.
  std::vector<Eigen::VectorXd> q;
  std::vector<int> knot_of;  // knot index of each input point
  for (std::size_t k = 0; k < configurations.size(); ++k) {
    if (!q.empty() && (configurations[k] - q.back()).cwiseAbs().maxCoeff() <= 1e-12) {
      res.notes.push_back("support points " + std::to_string(k) + " and " + std::to_string(k + 1) +
                          " have the same configuration; merged into one knot");
    } else {
      q.push_back(configurations[k]);
    }
    knot_of.push_back(static_cast<int>(q.size()) - 1);
  }
  if (q.size() <= 1) {
    if (configurations.size() == 1) res.notes.push_back("a single support point: nothing to traverse, duration 0");
    res.trajectory.dof = n;
    res.trajectory.t = {0.0};
    res.trajectory.coefficients.assign(static_cast<std::size_t>(n) * 6, 0.0);
    for (int a = 0; a < n && !q.empty(); ++a) res.trajectory.coefficients[static_cast<std::size_t>(a) * 6] = q[0][a];
    res.knot_of_support_point.assign(configurations.size(), 0.0);
    return res;
  }

  std::vector<double> t = initial_time_scale(q, v);
  const std::vector<std::vector<double>> y = per_joint(q, n);
  const double tol = 1e-12;
  for (;;) {
    const PieceRatios ratio = build_and_check(y, t, v, opt, nullptr);
    double worst = 0.0;
    for (std::size_t k = 0; k < ratio.velocity.size(); ++k) worst = std::max(worst, ratio.worst(k));
    if (worst <= 1 + tol) break;
    if (res.details.stretch_iterations >= opt.max_iterations) {
      // Uniform stretching by s scales q̇ by 1/s and q̈ by 1/s² exactly: one rescale
      // by the worst ratio (square-rooted for accelerations) meets every limit.
      double s = 1.0;
      for (std::size_t k = 0; k < ratio.velocity.size(); ++k) {
        s = std::max({s, ratio.velocity[k], std::sqrt(ratio.acceleration[k])});
      }
      s *= 1 + 1e-9;
      for (double& x : t) x *= s;
      res.details.rescaled = true;
      break;
    }
    ++res.details.stretch_iterations;
    // (3.4) violated: stretch exactly those intervals, h_k := α_k h_k.
    std::vector<double> h(t.size() - 1);
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
      h[k] = t[k + 1] - t[k];
      if (ratio.worst(k) <= 1 + tol) continue;
      const double factor =
          opt.rule == TimingOptions::StretchRule::kFixed
              ? opt.stretch
              : std::max({1.0 + 1e-6, ratio.velocity[k], std::sqrt(ratio.acceleration[k])});
      h[k] *= factor;
    }
    for (std::size_t k = 0; k + 1 < t.size(); ++k) t[k + 1] = t[k] + h[k];
  }
  build_and_check(y, t, v, opt, &res.trajectory);

  // The delivered trajectory's peaks, exact, whatever was checked: the cubic pieces in
  // closed form (q̇ quadratic, q̈ linear), the quintic ends by their derivatives' roots.
  for (int k = 0; k < res.trajectory.num_pieces(); ++k) {
    const double h = t[static_cast<std::size_t>(k + 1)] - t[static_cast<std::size_t>(k)];
    for (int a = 0; a < n; ++a) {
      const double* c = res.trajectory.coeffs(k, a);
      const bool cubic = c[4] == 0.0 && c[5] == 0.0;
      const double peak_v = cubic ? cubic_peak_velocity(c, h) : max_abs_derivative(c, h, 1);
      const double peak_a = cubic ? std::max(std::abs(2 * c[2]), std::abs(2 * c[2] + 6 * c[3] * h)) : max_abs_derivative(c, h, 2);
      res.max_velocity[a] = std::max(res.max_velocity[a], peak_v);
      res.max_acceleration[a] = std::max(res.max_acceleration[a], peak_a);
    }
  }
  for (int k : knot_of) res.knot_of_support_point.push_back(t[static_cast<std::size_t>(k)]);
  return res;
}

}  // namespace cellplan
