#include "cellplan/time_scaling.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace cellplan {
namespace detail {
namespace {

double horner(const double* c, int degree, double u) {
  double v = c[degree];
  for (int i = degree - 1; i >= 0; --i) v = v * u + c[i];
  return v;
}

/// Real roots of Σ c_i u^i (degree ≤ 5) in (lo, hi): the roots of the derivative
/// split [lo, hi] into monotone pieces, each holding at most one root, found by
/// bisection to machine precision.
void real_roots(const double* c, int degree, double lo, double hi, std::vector<double>& out) {
  while (degree > 0 && c[degree] == 0.0) --degree;
  if (degree <= 0) return;
  if (degree == 1) {
    const double r = -c[0] / c[1];
    if (r > lo && r < hi) out.push_back(r);
    return;
  }
  double dc[5];
  for (int i = 1; i <= degree; ++i) dc[i - 1] = i * c[i];
  std::vector<double> crit;
  real_roots(dc, degree - 1, lo, hi, crit);
  std::vector<double> edges{lo};
  edges.insert(edges.end(), crit.begin(), crit.end());
  edges.push_back(hi);
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    double a = edges[i], b = edges[i + 1];
    double fa = horner(c, degree, a), fb = horner(c, degree, b);
    if (fa == 0.0) {
      if (a > lo) out.push_back(a);
      continue;
    }
    if ((fa < 0) == (fb < 0)) continue;
    for (int it = 0; it < 200 && b - a > 1e-15 * std::max(1.0, std::abs(a)); ++it) {
      const double m = 0.5 * (a + b);
      const double fm = horner(c, degree, m);
      if ((fm < 0) == (fa < 0)) {
        a = m;
        fa = fm;
      } else {
        b = m;
      }
    }
    out.push_back(0.5 * (a + b));
  }
}

/// Polynomial coefficients (in u = t − t_k) of the cubic piece of (3.3) on
/// [t_k, t_k + h] from the knot values and moments.
void cubic_piece(double q0, double q1, double M0, double M1, double h, double* c) {
  c[0] = q0;
  c[1] = (q1 - q0) / h - h * (2 * M0 + M1) / 6;
  c[2] = M0 / 2;
  c[3] = (M1 - M0) / (6 * h);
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

double max_abs_derivative(const double* c, double h, int d) {
  double dc[6] = {c[0], c[1], c[2], c[3], c[4], c[5]};
  for (int k = 0; k < d; ++k) {
    for (int i = 0; i < 5; ++i) dc[i] = (i + 1) * dc[i + 1];
    dc[5] = 0;
  }
  double m = std::max(std::abs(dc[0]), std::abs(detail::horner(dc, 5, h)));
  double ddc[5];
  for (int i = 0; i < 5; ++i) ddc[i] = (i + 1) * dc[i + 1];
  std::vector<double> roots;
  detail::real_roots(ddc, 4, 0.0, h, roots);
  for (double u : roots) m = std::max(m, std::abs(detail::horner(dc, 5, u)));
  return m;
}

std::vector<double> initial_time_scale(const std::vector<Eigen::VectorXd>& q,
                                       const Eigen::VectorXd& v) {
  std::vector<double> t(q.size(), 0.0);
  for (std::size_t k = 1; k < q.size(); ++k) {
    t[k] = t[k - 1] + ((q[k] - q[k - 1]).cwiseAbs().cwiseQuotient(v)).maxCoeff();
  }
  return t;
}

std::vector<double> spline_moments(const std::vector<double>& t, const std::vector<double>& y) {
  const int M = static_cast<int>(t.size()) - 1;
  assert(M >= 1);
  auto h = [&](int k) { return t[k] - t[k - 1]; };  // h_k, k = 1..M
  std::vector<double> a(static_cast<std::size_t>(M + 1)), b(static_cast<std::size_t>(M + 1));
  double a_prev = 0, b_prev = 0;  // a_{-1} = b_{-1} = 0
  for (int k = 0; k <= M; ++k) {
    double lambda, mu, d;
    if (k == 0) {
      lambda = 1;
      mu = 0;
      d = 6 * (y[1] - y[0]) / (h(1) * h(1));
    } else if (k == M) {
      lambda = 0;  // the paper sets λ_M = 0, so a_M = 0
      mu = 1;
      d = 6 * (y[M - 1] - y[M]) / (h(M) * h(M));
    } else {
      mu = h(k) / (h(k) + h(k + 1));
      lambda = 1 - mu;
      d = 6 * ((y[k + 1] - y[k]) / h(k + 1) - (y[k] - y[k - 1]) / h(k)) / (h(k) + h(k + 1));
    }
    const double den = 2 + mu * a_prev;
    a[static_cast<std::size_t>(k)] = -lambda / den;
    b[static_cast<std::size_t>(k)] = (d - mu * b_prev) / den;
    a_prev = a[static_cast<std::size_t>(k)];
    b_prev = b[static_cast<std::size_t>(k)];
  }
  std::vector<double> Mk(static_cast<std::size_t>(M + 1));
  Mk[static_cast<std::size_t>(M)] = b[static_cast<std::size_t>(M)];
  for (int k = M - 1; k >= 0; --k) {
    Mk[static_cast<std::size_t>(k)] = a[static_cast<std::size_t>(k)] * Mk[static_cast<std::size_t>(k + 1)] + b[static_cast<std::size_t>(k)];
  }
  return Mk;
}

void Trajectory::evaluate(double time, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                          Eigen::VectorXd& qdd) const {
  q.resize(dof);
  qd.resize(dof);
  qdd.resize(dof);
  if (num_pieces() <= 0) {
    for (int a = 0; a < dof; ++a) {
      q[a] = coefficients.empty() ? 0.0 : coefficients[static_cast<std::size_t>(a) * 6];
      qd[a] = qdd[a] = 0;
    }
    return;
  }
  time = std::clamp(time, 0.0, duration());
  int k = static_cast<int>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
  k = std::clamp(k, 0, num_pieces() - 1);
  const double u = time - t[static_cast<std::size_t>(k)];
  for (int a = 0; a < dof; ++a) {
    const double* c = coeffs(k, a);
    q[a] = ((((c[5] * u + c[4]) * u + c[3]) * u + c[2]) * u + c[1]) * u + c[0];
    qd[a] = (((5 * c[5] * u + 4 * c[4]) * u + 3 * c[3]) * u + 2 * c[2]) * u + c[1];
    qdd[a] = ((20 * c[5] * u + 12 * c[4]) * u + 6 * c[3]) * u + 2 * c[2];
  }
}

std::vector<double> Trajectory::sample_times(int per_piece) const {
  std::vector<double> out;
  for (int k = 0; k < num_pieces(); ++k) {
    const double t0 = t[static_cast<std::size_t>(k)], h = t[static_cast<std::size_t>(k + 1)] - t0;
    for (int i = 0; i < per_piece; ++i) out.push_back(t0 + h * i / per_piece);
  }
  out.push_back(duration());
  return out;
}

namespace {

/// Per piece the largest ratios max|q̇^a|/v^a_max and max|q̈^a|/a^a_max over the joints.
struct PieceRatios {
  std::vector<double> velocity, acceleration;
  double worst(std::size_t k) const { return std::max(velocity[k], acceleration[k]); }
};

/// Splines through the knots at times t: fills traj and checks each piece (what is
/// checked, and how, follows the options).
PieceRatios build_and_check(const std::vector<Eigen::VectorXd>& q, const std::vector<double>& t,
                            const Eigen::VectorXd& v, const TimingOptions& opt, Trajectory& traj) {
  const int n = static_cast<int>(v.size());
  const int pieces = static_cast<int>(t.size()) - 1;
  traj.dof = n;
  traj.t = t;
  traj.coefficients.assign(static_cast<std::size_t>(pieces) * n * 6, 0.0);
  PieceRatios ratio;
  ratio.velocity.assign(static_cast<std::size_t>(pieces), 0.0);
  ratio.acceleration.assign(static_cast<std::size_t>(pieces), 0.0);
  std::vector<double> y(t.size());
  for (int a = 0; a < n; ++a) {
    for (std::size_t k = 0; k < t.size(); ++k) y[k] = q[k][a];
    const std::vector<double> Mk = spline_moments(t, y);
    for (int k = 0; k < pieces; ++k) {
      const double h = t[static_cast<std::size_t>(k + 1)] - t[static_cast<std::size_t>(k)];
      double* c = &traj.coefficients[(static_cast<std::size_t>(k) * n + a) * 6];
      detail::cubic_piece(y[static_cast<std::size_t>(k)], y[static_cast<std::size_t>(k + 1)],
                          Mk[static_cast<std::size_t>(k)], Mk[static_cast<std::size_t>(k + 1)], h, c);
      double cubic[6];
      std::copy(c, c + 6, cubic);
      if (opt.quintic_ends && k == 0) detail::add_quintic_start(Mk.front(), h, c);
      if (opt.quintic_ends && k == pieces - 1) detail::add_quintic_end(Mk.back(), h, c);
      const double* checked = opt.check_quintic ? c : cubic;
      auto peak = [&](int d) {
        return opt.check == TimingOptions::Check::kExact
                   ? max_abs_derivative(checked, h, d)
                   : detail::sampled_max_abs_derivative(checked, h, d, opt.z_steps);
      };
      const auto kk = static_cast<std::size_t>(k);
      ratio.velocity[kk] = std::max(ratio.velocity[kk], peak(1) / v[a]);
      if (opt.acceleration_limits) {
        ratio.acceleration[kk] = std::max(ratio.acceleration[kk], peak(2) / (*opt.acceleration_limits)[a]);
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
  const double tol = 1e-12;
  for (;;) {
    const PieceRatios ratio = build_and_check(q, t, v, opt, res.trajectory);
    double worst = 0.0;
    for (std::size_t k = 0; k < ratio.velocity.size(); ++k) worst = std::max(worst, ratio.worst(k));
    if (worst <= 1 + tol) break;
    if (res.stretch_iterations >= opt.max_iterations) {
      // Uniform stretching by s scales q̇ by 1/s and q̈ by 1/s² exactly: one rescale
      // by the worst ratio (square-rooted for accelerations) meets every limit.
      double s = 1.0;
      for (std::size_t k = 0; k < ratio.velocity.size(); ++k) {
        s = std::max({s, ratio.velocity[k], std::sqrt(ratio.acceleration[k])});
      }
      s *= 1 + 1e-9;
      for (double& x : t) x *= s;
      build_and_check(q, t, v, opt, res.trajectory);
      res.rescaled = true;
      break;
    }
    ++res.stretch_iterations;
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

  // The delivered trajectory's peaks, exact, whatever was checked.
  for (int k = 0; k < res.trajectory.num_pieces(); ++k) {
    const double h = t[static_cast<std::size_t>(k + 1)] - t[static_cast<std::size_t>(k)];
    for (int a = 0; a < n; ++a) {
      res.max_velocity[a] = std::max(res.max_velocity[a], max_abs_derivative(res.trajectory.coeffs(k, a), h, 1));
      res.max_acceleration[a] = std::max(res.max_acceleration[a], max_abs_derivative(res.trajectory.coeffs(k, a), h, 2));
    }
  }
  for (int k : knot_of) res.knot_of_support_point.push_back(t[static_cast<std::size_t>(k)]);
  return res;
}

}  // namespace cellplan
