#include "cellplan/trajectory.h"

#include <algorithm>
#include <cmath>

namespace cellplan {

int Trajectory::piece_at(double time) const {
  if (num_pieces() <= 0) return 0;
  time = std::clamp(time, 0.0, duration());
  const int k = static_cast<int>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
  return std::clamp(k, 0, num_pieces() - 1);
}

namespace {

/// q and its first three derivatives of one polynomial at u (Horner with derivatives).
void derivatives_at(const double* c, int order, double u, double out[4]) {
  double p0 = 0, p1 = 0, p2 = 0, p3 = 0;
  for (int i = order - 1; i >= 0; --i) {
    p3 = p3 * u + 3 * p2;
    p2 = p2 * u + 2 * p1;
    p1 = p1 * u + p0;
    p0 = p0 * u + c[i];
  }
  out[0] = p0;
  out[1] = p1;
  out[2] = p2;
  out[3] = p3;
}

}  // namespace

void Trajectory::evaluate(double time, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd) const {
  Eigen::VectorXd qddd;
  evaluate(time, q, qd, qdd, qddd);
}

void Trajectory::evaluate(double time, Eigen::VectorXd& q, Eigen::VectorXd& qd, Eigen::VectorXd& qdd,
                          Eigen::VectorXd& qddd) const {
  q.resize(dof);
  qd.resize(dof);
  qdd.resize(dof);
  qddd.resize(dof);
  if (num_pieces() <= 0) {
    for (int a = 0; a < dof; ++a) {
      q[a] = coefficients.empty() ? 0.0 : coefficients[static_cast<std::size_t>(a) * static_cast<std::size_t>(order)];
      qd[a] = qdd[a] = qddd[a] = 0;
    }
    return;
  }
  const int k = piece_at(time);
  const double u = std::clamp(time, 0.0, duration()) - t[static_cast<std::size_t>(k)];
  for (int a = 0; a < dof; ++a) {
    double d[4];
    derivatives_at(coeffs(k, a), order, u, d);
    q[a] = d[0];
    qd[a] = d[1];
    qdd[a] = d[2];
    qddd[a] = d[3];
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

std::vector<double> sample_times_between(const std::vector<double>& knots, int per_interval) {
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double t0 = knots[k], h = knots[k + 1] - t0;
    if (!(h > 0)) continue;
    for (int i = 0; i < per_interval; ++i) out.push_back(t0 + h * i / per_interval);
  }
  out.push_back(knots.empty() ? 0.0 : knots.back());
  return out;
}

DerivativeMaxima derivative_maxima(const Trajectory& tr) {
  DerivativeMaxima m;
  const int n = tr.dof;
  m.velocity = m.acceleration = m.jerk = Eigen::VectorXd::Zero(n);
  m.velocity_time.assign(static_cast<std::size_t>(n), 0.0);
  m.acceleration_time.assign(static_cast<std::size_t>(n), 0.0);
  m.jerk_time.assign(static_cast<std::size_t>(n), 0.0);
  for (int k = 0; k < tr.num_pieces(); ++k) {
    const double t0 = tr.t[static_cast<std::size_t>(k)], h = tr.t[static_cast<std::size_t>(k + 1)] - t0;
    for (int a = 0; a < n; ++a) {
      const double* c = tr.coeffs(k, a);
      double at = 0;
      const double v = polynomial_max_abs(c, tr.order, h, 1, &at);
      if (v > m.velocity[a]) {
        m.velocity[a] = v;
        m.velocity_time[static_cast<std::size_t>(a)] = t0 + at;
      }
      const double acc = polynomial_max_abs(c, tr.order, h, 2, &at);
      if (acc > m.acceleration[a]) {
        m.acceleration[a] = acc;
        m.acceleration_time[static_cast<std::size_t>(a)] = t0 + at;
      }
      const double j = polynomial_max_abs(c, tr.order, h, 3, &at);
      if (j > m.jerk[a]) {
        m.jerk[a] = j;
        m.jerk_time[static_cast<std::size_t>(a)] = t0 + at;
      }
      if (k > 0) {
        // q̈ at the end of the previous piece against the start of this one.
        const double hp = t0 - tr.t[static_cast<std::size_t>(k - 1)];
        double prev[4], here[4];
        derivatives_at(tr.coeffs(k - 1, a), tr.order, hp, prev);
        derivatives_at(c, tr.order, 0.0, here);
        const double scale = std::max({1.0, std::abs(prev[2]), std::abs(here[2])});
        if (std::abs(prev[2] - here[2]) > 1e-7 * scale) m.acceleration_continuous = false;
      }
    }
  }
  return m;
}

Trajectory slowed_down(const Trajectory& tr, double c) {
  Trajectory out = tr;
  for (double& x : out.t) x *= c;
  const double inv = 1.0 / c;
  for (int k = 0; k < out.num_pieces(); ++k) {
    for (int a = 0; a < out.dof; ++a) {
      double* p = out.coeffs(k, a);
      double f = 1.0;
      for (int i = 0; i < out.order; ++i) {
        p[i] *= f;
        f *= inv;
      }
    }
  }
  return out;
}

}  // namespace cellplan
