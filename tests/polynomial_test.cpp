// Polynomials: roots, exact extrema and composition against brute force.
#include "cellplan/polynomial.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "cellplan/random.h"
#include "cellplan/trajectory.h"

namespace cellplan {
namespace {

double sampled_max_abs(const double* c, int order, double h, int d, int samples) {
  double dc[kMaxPolynomialOrder];
  const int m = polynomial_derivative(c, order, d, dc);
  double best = 0;
  for (int i = 0; i <= samples; ++i) best = std::max(best, std::abs(polynomial_value(dc, m, h * i / samples)));
  return best;
}

TEST(Polynomial, MaxAbsEqualsDenseSamplingUpToDegreeNine) {
  Rng rng(1);
  for (int trial = 0; trial < 400; ++trial) {
    const int order = 2 + static_cast<int>(rng.next() % 9);
    double c[kMaxPolynomialOrder];
    for (int i = 0; i < order; ++i) c[i] = rng.uniform(-3, 3);
    const double h = rng.uniform(0.1, 2.0);
    for (int d = 0; d <= std::min(3, order - 1); ++d) {
      const double exact = polynomial_max_abs(c, order, h, d);
      const double sampled = sampled_max_abs(c, order, h, d, 20000);
      EXPECT_GE(exact, sampled - 1e-12 * (1 + sampled)) << "order " << order << " d " << d;  // never below a sample
      EXPECT_LE(exact, sampled * (1 + 1e-6) + 1e-9) << "order " << order << " d " << d;      // and attained
    }
  }
}

TEST(Polynomial, RealRootsAreRootsAndNoSignChangeIsMissed) {
  Rng rng(2);
  for (int trial = 0; trial < 300; ++trial) {
    // A product of known linear factors: every root is simple and known.
    const int degree = 1 + static_cast<int>(rng.next() % 8);
    std::vector<double> roots;
    double c[kMaxPolynomialOrder] = {1};
    int order = 1;
    for (int k = 0; k < degree; ++k) {
      const double r = rng.uniform(-2, 2);
      roots.push_back(r);
      double next[kMaxPolynomialOrder] = {0};
      for (int i = 0; i < order; ++i) {
        next[i + 1] += c[i];
        next[i] -= r * c[i];
      }
      ++order;
      std::copy(next, next + order, c);
    }
    std::sort(roots.begin(), roots.end());
    // Well separated roots only: the bisection resolves them to machine precision.
    bool separated = true;
    for (std::size_t k = 1; k < roots.size(); ++k) separated &= roots[k] - roots[k - 1] > 1e-3;
    if (!separated) continue;
    double found[kMaxPolynomialOrder];
    const int count = polynomial_real_roots(c, order, -3, 3, found);
    ASSERT_EQ(count, degree) << "trial " << trial;
    for (int k = 0; k < count; ++k) EXPECT_NEAR(found[k], roots[static_cast<std::size_t>(k)], 1e-9);
  }
}

TEST(Polynomial, CompositionEqualsNestedEvaluation) {
  Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    double outer[4], inner[4], out[kMaxPolynomialOrder];
    for (double& x : outer) x = rng.uniform(-2, 2);
    for (double& x : inner) x = rng.uniform(-2, 2);
    const int inner_order = 2 + static_cast<int>(rng.next() % 3);
    const int order = polynomial_compose(outer, 4, inner, inner_order, out);
    EXPECT_EQ(order, 3 * (inner_order - 1) + 1);
    for (double u : {-1.0, -0.3, 0.0, 0.5, 1.2}) {
      const double direct = polynomial_value(outer, 4, polynomial_value(inner, inner_order, u));
      EXPECT_NEAR(polynomial_value(out, order, u), direct, 1e-9 * (1 + std::abs(direct)));
    }
  }
}

TEST(Trajectory, SlowingDownScalesTheDerivativesExactly) {
  Trajectory tr;
  tr.dof = 1;
  tr.order = 4;
  tr.t = {0.0, 1.0};
  tr.coefficients = {0.2, 1.0, -0.5, 0.3};
  const Trajectory slow = slowed_down(tr, 2.0);
  Eigen::VectorXd q, qd, qdd, qddd, s, sd, sdd, sddd;
  for (double t : {0.0, 0.25, 0.7, 1.0}) {
    tr.evaluate(t, q, qd, qdd, qddd);
    slow.evaluate(2 * t, s, sd, sdd, sddd);
    EXPECT_NEAR(s[0], q[0], 1e-15);
    EXPECT_NEAR(sd[0], qd[0] / 2, 1e-15);
    EXPECT_NEAR(sdd[0], qdd[0] / 4, 1e-15);
    EXPECT_NEAR(sddd[0], qddd[0] / 8, 1e-15);
  }
}

}  // namespace
}  // namespace cellplan
