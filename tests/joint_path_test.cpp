// The geometric path q(s): interpolation, continuity, natural ends, position limits.
#include "cellplan/joint_path.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cellplan/random.h"

namespace cellplan {
namespace {

std::vector<Eigen::VectorXd> random_walk(Rng& rng, int count, int n, double step) {
  std::vector<Eigen::VectorXd> q;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < count; ++k) {
    for (int a = 0; a < n; ++a) x[a] += rng.uniform(-step, step);
    q.push_back(x);
  }
  return q;
}

/// q, q', q'' of piece k at its local σ.
void piece_at(const JointPath& p, int k, int a, double u, double out[3]) {
  const double* c = p.coeffs(k, a);
  out[0] = c[0] + u * (c[1] + u * (c[2] + u * c[3]));
  out[1] = c[1] + u * (2 * c[2] + 3 * c[3] * u);
  out[2] = 2 * c[2] + 6 * c[3] * u;
}

TEST(JointPath, InterpolatesIsC2AndNaturalAtTheEnds) {
  Rng rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + static_cast<int>(rng.next() % 6), count = 2 + static_cast<int>(rng.next() % 14);
    const auto q = random_walk(rng, count, n, 1.0);
    Eigen::VectorXd v(n);
    for (int a = 0; a < n; ++a) v[a] = rng.uniform(0.3, 3.0);
    const Eigen::VectorXd inf = Eigen::VectorXd::Constant(n, HUGE_VAL);
    const JointPathResult r = make_joint_path(q, v, -inf, inf);
    ASSERT_TRUE(r.ok);
    const JointPath& p = r.path;
    // Through every configuration exactly (≤ 1e-9 rad), at knots on the time scale (3.1).
    for (int k = 0; k < count; ++k) {
      const Eigen::VectorXd x = p.position(p.s[static_cast<std::size_t>(p.knot_of_point[static_cast<std::size_t>(k)])]);
      EXPECT_LT((x - q[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff(), 1e-9);
      if (k > 0) {
        const double tau = (q[static_cast<std::size_t>(k)] - q[static_cast<std::size_t>(k - 1)]).cwiseAbs().cwiseQuotient(v).maxCoeff();
        EXPECT_NEAR(p.s[static_cast<std::size_t>(k)] - p.s[static_cast<std::size_t>(k - 1)], tau, 1e-12);
      }
    }
    // C² at the interior knots.
    for (int k = 1; k < p.num_pieces(); ++k) {
      const double h = p.s[static_cast<std::size_t>(k)] - p.s[static_cast<std::size_t>(k - 1)];
      for (int a = 0; a < n; ++a) {
        double left[3], right[3];
        piece_at(p, k - 1, a, h, left);
        piece_at(p, k, a, 0.0, right);
        for (int d = 0; d < 3; ++d) EXPECT_NEAR(left[d], right[d], 1e-9 * (1 + std::abs(right[d]))) << "derivative " << d;
      }
    }
    // Natural ends: q''(0) = q''(S) = 0.
    Eigen::VectorXd x, dx, ddx;
    p.evaluate(0.0, x, dx, ddx);
    EXPECT_LT(ddx.cwiseAbs().maxCoeff(), 1e-9);
    p.evaluate(p.length(), x, dx, ddx);
    EXPECT_LT(ddx.cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(JointPath, StaysInsideThePositionLimitsExactly) {
  Rng rng(2);
  int with_insertions = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng.next() % 4), count = 3 + static_cast<int>(rng.next() % 10);
    // Configurations inside [−1, 1], some close to a bound: a spline through them
    // overshoots unless the path is repaired.
    std::vector<Eigen::VectorXd> q;
    for (int k = 0; k < count; ++k) {
      Eigen::VectorXd x(n);
      for (int a = 0; a < n; ++a) x[a] = rng.uniform() < 0.3 ? (rng.uniform() < 0.5 ? 0.999 : -0.999) : rng.uniform(-1, 1);
      q.push_back(x);
    }
    const Eigen::VectorXd lo = -Eigen::VectorXd::Ones(n), hi = Eigen::VectorXd::Ones(n);
    const JointPathResult r = make_joint_path(q, Eigen::VectorXd::Ones(n), lo, hi);
    ASSERT_TRUE(r.ok) << r.message;
    with_insertions += r.path.inserted_knots > 0 ? 1 : 0;
    // The exact piece ranges and dense sampling agree: no overshoot anywhere.
    for (int k = 0; k < r.path.num_pieces(); ++k) {
      for (int a = 0; a < n; ++a) {
        double rlo, rhi;
        path_piece_range(r.path, k, a, 0, rlo, rhi);
        EXPECT_GE(rlo, -1 - 1e-12);
        EXPECT_LE(rhi, 1 + 1e-12);
      }
    }
    for (int i = 0; i <= 5000; ++i) {
      const Eigen::VectorXd x = r.path.position(r.path.length() * i / 5000);
      EXPECT_LE(x.cwiseAbs().maxCoeff(), 1 + 1e-12);
    }
    // Still through every configuration.
    for (int k = 0; k < count; ++k) {
      const Eigen::VectorXd x = r.path.position(r.path.s[static_cast<std::size_t>(r.path.knot_of_point[static_cast<std::size_t>(k)])]);
      EXPECT_LT((x - q[static_cast<std::size_t>(k)]).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  EXPECT_GT(with_insertions, 10);  // the repair was exercised
}

TEST(JointPath, ATurnExactlyAtTheLimitIsReportedNotOvershot) {
  // q goes up to its bound and back down asymmetrically: every cubic spline through
  // these points crosses the bound near the middle knot.
  const std::vector<Eigen::VectorXd> q{Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 1.0),
                                       Eigen::VectorXd::Constant(1, 0.9), Eigen::VectorXd::Constant(1, -0.5)};
  const JointPathResult r = make_joint_path(q, Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, -2.0),
                                            Eigen::VectorXd::Constant(1, 1.0));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("position range of joint 1"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("support points"), std::string::npos) << r.message;
}

TEST(JointPath, EqualConsecutiveConfigurationsShareAKnot) {
  const std::vector<Eigen::VectorXd> q{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0.5), Eigen::Vector2d(1, 0.5),
                                       Eigen::Vector2d(2, 0)};
  const JointPathResult r = make_joint_path(q, Eigen::Vector2d(1, 1), -Eigen::Vector2d::Constant(9), Eigen::Vector2d::Constant(9));
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.path.num_pieces(), 2);
  EXPECT_EQ(r.path.knot_of_point, (std::vector<int>{0, 1, 1, 2}));
  EXPECT_FALSE(r.notes.empty());
}

TEST(JointPath, ASinglePointIsAPathOfLengthZero) {
  const JointPathResult r = make_joint_path({Eigen::Vector2d(0.3, -0.2)}, Eigen::Vector2d(1, 1),
                                            -Eigen::Vector2d::Ones(), Eigen::Vector2d::Ones());
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.path.num_pieces(), 0);
  EXPECT_EQ(r.path.length(), 0.0);
  EXPECT_EQ(r.path.position(0.0), Eigen::Vector2d(0.3, -0.2));
}

}  // namespace
}  // namespace cellplan
