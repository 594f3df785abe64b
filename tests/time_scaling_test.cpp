// SOTOS: the spline, its recursion, the exact limit check and the stretching loop.
#include "cellplan/time_scaling.h"

#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "cellplan/random.h"

namespace cellplan {
namespace {

std::vector<Eigen::VectorXd> random_configurations(Rng& rng, int count, int n, double spread) {
  std::vector<Eigen::VectorXd> q;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < count; ++k) {
    for (int a = 0; a < n; ++a) x[a] += rng.uniform(-spread, spread);
    q.push_back(x);
  }
  return q;
}

TEST(SplineMoments, RecursionEqualsADenseSolveOf3_3) {
  Rng rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const int M = 1 + static_cast<int>(rng.next() % 12);
    std::vector<double> t{0.0}, y{rng.uniform(-1, 1)};
    for (int k = 1; k <= M; ++k) {
      t.push_back(t.back() + rng.uniform(0.05, 2.0));
      y.push_back(rng.uniform(-2, 2));
    }
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(M + 1, M + 1);
    Eigen::VectorXd d(M + 1);
    auto h = [&](int k) { return t[static_cast<std::size_t>(k)] - t[static_cast<std::size_t>(k - 1)]; };
    for (int k = 0; k <= M; ++k) {
      A(k, k) = 2;
      if (k == 0) {
        A(0, 1) = 1;
        d[0] = 6 * (y[1] - y[0]) / (h(1) * h(1));
      } else if (k == M) {
        A(M, M - 1) = 1;
        d[M] = 6 * (y[static_cast<std::size_t>(M - 1)] - y[static_cast<std::size_t>(M)]) / (h(M) * h(M));
      } else {
        const double mu = h(k) / (h(k) + h(k + 1));
        A(k, k - 1) = mu;
        A(k, k + 1) = 1 - mu;
        d[k] = 6 * ((y[static_cast<std::size_t>(k + 1)] - y[static_cast<std::size_t>(k)]) / h(k + 1) -
                    (y[static_cast<std::size_t>(k)] - y[static_cast<std::size_t>(k - 1)]) / h(k)) / (h(k) + h(k + 1));
      }
    }
    const Eigen::VectorXd dense = A.partialPivLu().solve(d);
    const std::vector<double> rec = spline_moments(t, y);
    for (int k = 0; k <= M; ++k) EXPECT_NEAR(rec[static_cast<std::size_t>(k)], dense[k], 1e-9 * (1 + std::abs(dense[k])));
  }
}

TEST(MaxAbsDerivative, MatchesDenseSampling) {
  Rng rng(2);
  for (int trial = 0; trial < 500; ++trial) {
    double c[6];
    for (double& x : c) x = rng.uniform(-3, 3);
    const double h = rng.uniform(0.1, 2.0);
    for (int d = 0; d <= 2; ++d) {
      const double exact = max_abs_derivative(c, h, d);
      double sampled = 0;
      for (int i = 0; i <= 20000; ++i) {
        const double u = h * i / 20000;
        double v = 0;
        for (int p = d; p <= 5; ++p) {
          double f = 1;
          for (int j = 0; j < d; ++j) f *= p - j;
          v += f * c[p] * std::pow(u, p - d);
        }
        sampled = std::max(sampled, std::abs(v));
      }
      EXPECT_GE(exact, sampled - 1e-12);                     // never below a sample
      EXPECT_LE(exact, sampled * (1 + 1e-6) + 1e-9);         // and attained
    }
  }
}

/// Checks the spline properties of a delivered trajectory through q.
void check_spline(const TimeScalingResult& r, const std::vector<Eigen::VectorXd>& q, bool quintic) {
  const Trajectory& tr = r.trajectory;
  const int n = tr.dof;
  Eigen::VectorXd x, xd, xdd, y, yd, ydd;
  for (std::size_t k = 0; k < q.size(); ++k) {
    tr.evaluate(r.knot_of_support_point[k], x, xd, xdd);
    EXPECT_LT((x - q[k]).cwiseAbs().maxCoeff(), 1e-9) << "interpolation at t_" << k;
  }
  // C² continuity at interior knots: both adjacent pieces agree in q, q̇, q̈.
  for (int k = 1; k < tr.num_pieces(); ++k) {
    const double tk = tr.t[static_cast<std::size_t>(k)], h = tk - tr.t[static_cast<std::size_t>(k - 1)];
    for (int a = 0; a < n; ++a) {
      const double* c = tr.coeffs(k - 1, a);
      const double* e = tr.coeffs(k, a);
      const double v0 = c[0] + h * (c[1] + h * (c[2] + h * (c[3] + h * (c[4] + h * c[5]))));
      const double v1 = c[1] + h * (2 * c[2] + h * (3 * c[3] + h * (4 * c[4] + h * 5 * c[5])));
      const double v2 = 2 * c[2] + h * (6 * c[3] + h * (12 * c[4] + h * 20 * c[5]));
      EXPECT_NEAR(v0, e[0], 1e-9);
      EXPECT_NEAR(v1, e[1], 1e-8);
      EXPECT_NEAR(v2, 2 * e[2], 1e-7);
    }
  }
  tr.evaluate(0, x, xd, xdd);
  tr.evaluate(tr.duration(), y, yd, ydd);
  EXPECT_LT(xd.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(yd.cwiseAbs().maxCoeff(), 1e-9);
  if (quintic) {
    EXPECT_LT(xdd.cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(ydd.cwiseAbs().maxCoeff(), 1e-9);
  }
}

/// Peak |q̇^a|/v^a and |q̈^a|/a^a on dense sampling of the delivered trajectory.
std::pair<double, double> dense_peaks(const Trajectory& tr, const Eigen::VectorXd& v,
                                      const std::optional<Eigen::VectorXd>& acc) {
  double pv = 0, pa = 0;
  Eigen::VectorXd x, xd, xdd;
  for (int k = 0; k < tr.num_pieces(); ++k) {
    const double t0 = tr.t[static_cast<std::size_t>(k)], h = tr.t[static_cast<std::size_t>(k + 1)] - t0;
    for (int i = 0; i <= 200; ++i) {
      tr.evaluate(t0 + h * i / 200, x, xd, xdd);
      pv = std::max(pv, xd.cwiseAbs().cwiseQuotient(v).maxCoeff());
      if (acc) pa = std::max(pa, xdd.cwiseAbs().cwiseQuotient(*acc).maxCoeff());
    }
  }
  return {pv, pa};
}

TEST(Sotos, DeliversASplineWithinTheLimitsOnRandomInput) {
  Rng rng(3);
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 1 + static_cast<int>(rng.next() % 6), count = 2 + static_cast<int>(rng.next() % 15);
    const auto q = random_configurations(rng, count, n, 1.5);
    Eigen::VectorXd v(n);
    for (int a = 0; a < n; ++a) v[a] = rng.uniform(0.2, 3.0);
    TimingOptions opt;
    opt.quintic_ends = trial % 3 != 0;
    opt.rule = trial % 2 ? TimingOptions::StretchRule::kExceedance : TimingOptions::StretchRule::kFixed;
    if (trial % 4 == 0) {
      Eigen::VectorXd acc(n);
      for (int a = 0; a < n; ++a) acc[a] = rng.uniform(0.5, 5.0);
      opt.acceleration_limits = acc;
    }
    const TimeScalingResult r = time_scale(q, v, opt);
    check_spline(r, q, opt.quintic_ends);
    const auto [pv, pa] = dense_peaks(r.trajectory, v, opt.acceleration_limits);
    EXPECT_LE(pv, 1 + 1e-9) << "trial " << trial;
    EXPECT_LE(pa, 1 + 1e-9) << "trial " << trial;
    EXPECT_LE((r.max_velocity.cwiseQuotient(v)).maxCoeff(), 1 + 1e-9);
    EXPECT_GE(r.trajectory.duration(), r.initial_time_scale.back() - 1e-12);
  }
}

TEST(Sotos, PaperModeChecksOnlyTheCubic) {
  // With quintic ends but the cubic checked, the end pieces can exceed v_max: the
  // default mode never does.
  Rng rng(4);
  int exceeded = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto q = random_configurations(rng, 6, 3, 1.0);
    const Eigen::VectorXd v = Eigen::VectorXd::Ones(3);
    TimingOptions paper;
    paper.check_quintic = false;
    const TimeScalingResult rp = time_scale(q, v, paper);
    const TimeScalingResult rd = time_scale(q, v, TimingOptions{});
    exceeded += rp.max_velocity.maxCoeff() > 1 + 1e-9 ? 1 : 0;
    EXPECT_LE(rd.max_velocity.maxCoeff(), 1 + 1e-9);
  }
  EXPECT_GT(exceeded, 0);
}

TEST(Sotos, SampledZStepCheckTerminates) {
  Rng rng(5);
  const auto q = random_configurations(rng, 11, 4, 1.0);
  TimingOptions opt;
  opt.check = TimingOptions::Check::kSampled;
  opt.z_steps = 10;
  const TimeScalingResult r = time_scale(q, Eigen::VectorXd::Ones(4), opt);
  check_spline(r, q, true);
  // Sampling can miss a peak between samples, by little.
  EXPECT_LE(r.max_velocity.maxCoeff(), 1.05);
}

TEST(Sotos, IterationCapFallsBackToAUniformRescale) {
  Rng rng(6);
  const auto q = random_configurations(rng, 8, 2, 1.0);
  TimingOptions opt;
  opt.max_iterations = 1;
  const TimeScalingResult r = time_scale(q, Eigen::Vector2d(1, 1), opt);
  EXPECT_TRUE(r.details.rescaled);
  EXPECT_LE(r.max_velocity.maxCoeff(), 1 + 1e-9);
}

TEST(Sotos, SingleSupportPoint) {
  const TimeScalingResult r = time_scale({Eigen::Vector2d(0.5, 1.0)}, Eigen::Vector2d(1, 1), TimingOptions{});
  EXPECT_EQ(r.trajectory.duration(), 0.0);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes[0].find("single support point"), std::string::npos);
  Eigen::VectorXd x, xd, xdd;
  r.trajectory.evaluate(0.0, x, xd, xdd);
  EXPECT_EQ(x, Eigen::Vector2d(0.5, 1.0));
  EXPECT_EQ(r.trajectory.sample_times(10).size(), 1u);
}

TEST(Sotos, RepeatedConfigurationsAreMerged) {
  const std::vector<Eigen::VectorXd> q{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0.5), Eigen::Vector2d(1, 0.5),
                                       Eigen::Vector2d(2, 0)};
  const TimeScalingResult r = time_scale(q, Eigen::Vector2d(1, 1), TimingOptions{});
  EXPECT_EQ(r.trajectory.num_pieces(), 2);
  ASSERT_EQ(r.knot_of_support_point.size(), 4u);
  EXPECT_EQ(r.knot_of_support_point[1], r.knot_of_support_point[2]);
  EXPECT_FALSE(r.notes.empty());
  check_spline(r, q, true);
}

TEST(Sotos, TimeScale3_1) {
  const std::vector<Eigen::VectorXd> q{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, -3), Eigen::Vector2d(0.5, -3)};
  const auto t = initial_time_scale(q, Eigen::Vector2d(0.5, 2));
  EXPECT_DOUBLE_EQ(t[1], 2.0);   // max(1/0.5, 3/2)
  EXPECT_DOUBLE_EQ(t[2], 3.0);   // + 0.5/0.5
}

}  // namespace
}  // namespace cellplan
