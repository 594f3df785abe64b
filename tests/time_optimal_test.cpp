// The time-optimal parameterisation: the paper's path, random paths with every kind of
// limit, torque limits verified by KDL, jerk limits, degenerate paths, convergence.
#include "cellplan/time_optimal.h"

#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include "cellplan/candidates.h"
#include "cellplan/planner.h"
#include "cellplan/random.h"
#include "cellplan/urdf_loader.h"
#include "kdl_support.h"
#include "test_support.h"

namespace cellplan {
namespace {

/// The paper's planned path: configuration 1 at all 11 points.
std::vector<Eigen::VectorXd> paper_path() {
  static const std::vector<Eigen::VectorXd> q = [] {
    const Cell& cell = testing::paper_cell();
    const Plan plan = plan_cell(cell);
    return sequence_configurations(plan.graph, plan.path.sequence);
  }();
  return q;
}

JointPath path_through(const std::vector<Eigen::VectorXd>& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lo,
                       const Eigen::VectorXd& hi) {
  JointPathResult r = make_joint_path(q, v, lo, hi);
  EXPECT_TRUE(r.ok) << r.message;
  return r.path;
}

JointPath paper_joint_path() {
  const Cell& cell = testing::paper_cell();
  return path_through(paper_path(), cell.planner.velocity_limits, cell.group.limits.lower(), cell.group.limits.upper());
}

/// Largest ratio of |q̇|, |q̈|, |q⃛| to the limits over dense samples: `per_piece` samples
/// in every piece of the trajectory (the pieces are the grid intervals).
struct Dense {
  double velocity = 0, acceleration = 0, jerk = 0;
};
Dense dense_ratios(const Trajectory& tr, const PathLimits& lim, int per_piece) {
  Dense d;
  Eigen::VectorXd q, qd, qdd, qddd;
  for (int k = 0; k < tr.num_pieces(); ++k) {
    const double t0 = tr.t[static_cast<std::size_t>(k)], h = tr.t[static_cast<std::size_t>(k + 1)] - t0;
    for (int i = 0; i <= per_piece; ++i) {
      // Inside the piece (its own polynomial at both ends).
      const double u = h * i / per_piece;
      const int n = tr.dof;
      for (int a = 0; a < n; ++a) {
        double c[kMaxPolynomialOrder], v[kMaxPolynomialOrder];
        std::copy(tr.coeffs(k, a), tr.coeffs(k, a) + tr.order, c);
        int m = polynomial_derivative(c, tr.order, 1, v);
        d.velocity = std::max(d.velocity, std::abs(polynomial_value(v, m, u)) / lim.velocity[a]);
        if (lim.acceleration) {
          m = polynomial_derivative(c, tr.order, 2, v);
          d.acceleration = std::max(d.acceleration, std::abs(polynomial_value(v, m, u)) / (*lim.acceleration)[a]);
        }
        if (lim.jerk) {
          m = polynomial_derivative(c, tr.order, 3, v);
          d.jerk = std::max(d.jerk, std::abs(polynomial_value(v, m, u)) / (*lim.jerk)[a]);
        }
      }
    }
  }
  return d;
}

TEST(TimeOptimal, PaperPathVelocityOnlyReachesTheKinematicOptimum) {
  const JointPath path = paper_joint_path();
  PathLimits lim;
  lim.velocity = Eigen::VectorXd::Ones(4);
  const ToppResult r = time_optimal_parameterization(path, lim);
  ASSERT_TRUE(r.ok) << r.message;
  // SOTOS needs 5.911 s; TOPP-RA on a uniform-knot cubic spline 4.61 s. The physical
  // lower bound Σ τ = 4.4924 s (infinite acceleration) is never beaten.
  EXPECT_LE(r.duration, 4.55);
  EXPECT_GE(r.duration, 4.4924);
  EXPECT_FALSE(r.details.rest_to_rest);  // velocity limits only: ṡ jumps at the ends
  RecordProperty("duration", std::to_string(r.duration));
  const DerivativeMaxima m = derivative_maxima(r.trajectory);
  EXPECT_LE(m.velocity.maxCoeff(), 1 + 1e-9);
  EXPECT_GT(m.velocity.maxCoeff(), 1 - 1e-6);  // the drives are used to their limit
  EXPECT_LE(dense_ratios(r.trajectory, lim, 100).velocity, 1 + 1e-9);
  // Finite everywhere, also where ṡ jumps.
  for (double x : r.trajectory.coefficients) ASSERT_TRUE(std::isfinite(x));
}

TEST(TimeOptimal, PaperPathWithAccelerationLimitsIsExactEverywhere) {
  const JointPath path = paper_joint_path();
  PathLimits lim;
  lim.velocity = Eigen::VectorXd::Ones(4);
  lim.acceleration = Eigen::VectorXd::Constant(4, 2.0);
  const ToppResult r = time_optimal_parameterization(path, lim);
  ASSERT_TRUE(r.ok) << r.message;
  // SOTOS: 7.065 s; TOPP-RA (uniform knots, 1000 grid points) 5.80 s.
  EXPECT_LE(r.duration, 5.50);
  EXPECT_GE(r.duration, kinematic_lower_bound(paper_path(), lim));
  EXPECT_TRUE(r.details.rest_to_rest);
  RecordProperty("duration", std::to_string(r.duration));
  // Dense sampling at 100× the grid and the exact maxima agree: no limit exceeded by
  // more than 1e-9 relative, and both are used.
  const Dense d = dense_ratios(r.trajectory, lim, 100);
  const DerivativeMaxima m = derivative_maxima(r.trajectory);
  EXPECT_LE(d.velocity, 1 + 1e-9);
  EXPECT_LE(d.acceleration, 1 + 1e-9);
  EXPECT_LE(m.velocity.maxCoeff(), 1 + 1e-9);
  EXPECT_LE(m.acceleration.cwiseQuotient(*lim.acceleration).maxCoeff(), 1 + 1e-9);
  EXPECT_GT(m.acceleration.maxCoeff(), 2 * (1 - 1e-3));
  EXPECT_LE(d.acceleration, m.acceleration.cwiseQuotient(*lim.acceleration).maxCoeff() + 1e-12);
  EXPECT_NEAR(r.max_acceleration.maxCoeff(), m.acceleration.maxCoeff(), 1e-9);
  // At rest at both ends, through every support point.
  Eigen::VectorXd q, qd, qdd;
  r.trajectory.evaluate(0, q, qd, qdd);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-12);
  r.trajectory.evaluate(r.duration, q, qd, qdd);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-9);
  const auto configs = paper_path();
  for (std::size_t k = 0; k < configs.size(); ++k) {
    r.trajectory.evaluate(r.knot_times[static_cast<std::size_t>(path.knot_of_point[k])], q, qd, qdd);
    EXPECT_LT((q - configs[k]).cwiseAbs().maxCoeff(), 1e-9) << "support point " << k + 1;
  }
}

TEST(TimeOptimal, DurationConvergesAsTheGridIsRefined) {
  const JointPath path = paper_joint_path();
  PathLimits lim;
  lim.velocity = Eigen::VectorXd::Ones(4);
  lim.acceleration = Eigen::VectorXd::Constant(4, 2.0);
  std::vector<double> T;
  for (int N : {50, 100, 200, 400, 800, 1600}) {
    ToppOptions o;
    o.grid_intervals = N;
    o.trajectory = false;
    o.phase_plane = false;
    const ToppResult r = time_optimal_parameterization(path, lim, o);
    ASSERT_TRUE(r.ok);
    T.push_back(r.duration);
  }
  // Finer grids are never slower (each constraint set contains the coarser one's
  // solutions up to O(Δ²)), and the differences shrink about twofold per doubling: the
  // rate is first order, O(1/N) (constant s̈ per interval cannot follow an active
  // acceleration limit exactly inside an interval).
  for (std::size_t i = 1; i < T.size(); ++i) EXPECT_LE(T[i], T[i - 1] + 1e-9);
  const double d1 = T[1] - T[2], d2 = T[3] - T[4], d3 = T[4] - T[5];
  EXPECT_LT(d2, 0.4 * d1);
  EXPECT_GT(d3, 0.0);
  RecordProperty("rate_per_doubling", std::to_string((T[3] - T[4]) / (T[4] - T[5])));
}

/// A random walk inside the limits, with `count` points.
std::vector<Eigen::VectorXd> random_path(Rng& rng, const PlanningGroup& g, int count, double step) {
  const int n = g.dof();
  std::vector<Eigen::VectorXd> q;
  Eigen::VectorXd x(n);
  for (int a = 0; a < n; ++a) {
    const double lo = std::max(g.limits.lower()[a], -3.0), hi = std::min(g.limits.upper()[a], 3.0);
    x[a] = rng.uniform(lo + 0.3 * (hi - lo), hi - 0.3 * (hi - lo));
  }
  for (int k = 0; k < count; ++k) {
    for (int a = 0; a < n; ++a) {
      const double lo = std::max(g.limits.lower()[a], -3.0), hi = std::min(g.limits.upper()[a], 3.0);
      x[a] = std::clamp(x[a] + rng.uniform(-step, step), lo + 0.05, hi - 0.05);
    }
    q.push_back(x);
  }
  return q;
}

int soak_count(const char* env, int fallback) {
  const char* v = std::getenv(env);
  return v ? std::max(1, std::atoi(v)) : fallback;
}

TEST(TimeOptimal, RandomPathsNeverExceedALimit) {
  // Seeded random paths on the paper's arm (4 joints) and the KR 6 (6 joints) with
  // velocity, acceleration, drive-moment and (some) jerk limits: no violation anywhere,
  // every support point hit, never faster than the kinematic lower bound.
  // CELLPLAN_TOPP_SOAK sets the count (10 000 for the soak run in docs/timing.md).
  const int count = soak_count("CELLPLAN_TOPP_SOAK", 10000);
  RobotModel arms[2] = {load_urdf(testing::source_path("cells/robots/paper_arm.urdf")),
                        load_urdf(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"))};
  const PlanningGroup groups[2] = {*make_planning_group(arms[0], "tip"), *make_planning_group(arms[1], "tool0")};
  RneaData data[2] = {RneaData(arms[0]), RneaData(arms[1])};
  Rng rng(20261215);
  int violations = 0, missed = 0, below_bound = 0, failed = 0, torque_cases = 0, jerk_cases = 0, repaired = 0, slowed = 0;
  for (int trial = 0; trial < count; ++trial) {
    const int robot = trial % 2;
    const RobotModel& model = arms[robot];
    const PlanningGroup& g = groups[robot];
    const int n = g.dof();
    const auto q = random_path(rng, g, 2 + static_cast<int>(rng.next() % 8), rng.uniform(0.05, 1.0));
    PathLimits lim;
    lim.velocity = Eigen::VectorXd(n);
    for (int a = 0; a < n; ++a) lim.velocity[a] = g.limits.velocity()[a] * rng.uniform(0.2, 1.0);
    if (rng.uniform() < 0.8) {
      lim.acceleration = Eigen::VectorXd(n);
      for (int a = 0; a < n; ++a) (*lim.acceleration)[a] = rng.uniform(1.0, 30.0);
    }
    const JointPathResult jp = make_joint_path(q, lim.velocity, g.limits.lower(), g.limits.upper());
    ASSERT_TRUE(jp.ok) << jp.message;
    if (rng.uniform() < 0.3) {
      // Drive moments between 1.2× and 3× the largest static torque along the path
      // (at least 0.5 N·m): the arm can always stand still, and the limit often binds.
      Eigen::VectorXd hold = Eigen::VectorXd::Zero(n);
      for (int i = 0; i <= 200; ++i) {
        const Eigen::VectorXd x = jp.path.position(jp.path.length() * i / 200);
        hold = hold.cwiseMax(inverse_dynamics_rnea(model, g.to_full(x), Eigen::VectorXd::Zero(model.dof),
                                                   Eigen::VectorXd::Zero(model.dof), standard_gravity(), data[robot])
                                 .cwiseAbs());
      }
      lim.drive_moment = Eigen::VectorXd(n);
      for (int a = 0; a < n; ++a) (*lim.drive_moment)[a] = std::max(0.5, hold[a] * rng.uniform(1.2, 3.0));
      lim.model = &model;
      lim.group = &g;
      ++torque_cases;
    }
    if (trial % 100 == 7) {
      lim.jerk = Eigen::VectorXd(n);
      for (int a = 0; a < n; ++a) (*lim.jerk)[a] = rng.uniform(20.0, 400.0);
      ++jerk_cases;
    }
    const ToppResult r = time_optimal_parameterization(jp.path, lim);
    if (!r.ok) {
      ++failed;  // a static torque limit can make a path infeasible: never here (≥ 1.2× holding)
      ADD_FAILURE() << "trial " << trial << ": " << r.message;
      continue;
    }
    repaired += r.details.repairs > 0 && !lim.jerk ? 1 : 0;
    slowed += r.details.slowdown > 1 && lim.jerk ? 1 : 0;
    EXPECT_TRUE(lim.jerk || r.details.slowdown == 1.0) << "trial " << trial;  // without jerk limits no slow-down is needed
    // Exact maxima from the delivered polynomials (independent of the solver's own
    // certificate).
    const DerivativeMaxima m = derivative_maxima(r.trajectory);
    bool bad = m.velocity.cwiseQuotient(lim.velocity).maxCoeff() > 1 + 1e-9;
    if (lim.acceleration) bad |= m.acceleration.cwiseQuotient(*lim.acceleration).maxCoeff() > 1 + 1e-9;
    if (lim.jerk) bad |= m.jerk.cwiseQuotient(*lim.jerk).maxCoeff() > 1 + 1e-9;
    if (lim.drive_moment) {
      // Sampled torques (RNEA) never above the limits (the certificate is a bound).
      Eigen::VectorXd x, xd, xdd;
      const int samples = 4 * r.trajectory.num_pieces();
      for (int i = 0; i <= samples && !bad; ++i) {
        r.trajectory.evaluate(r.duration * i / samples, x, xd, xdd);
        Eigen::VectorXd Qd = Eigen::VectorXd::Zero(model.dof), Qdd = Qd;
        for (int a = 0; a < n; ++a) {
          Qd[g.q_indices[static_cast<std::size_t>(a)]] = xd[a];
          Qdd[g.q_indices[static_cast<std::size_t>(a)]] = xdd[a];
        }
        const Eigen::VectorXd& tau = inverse_dynamics_rnea(model, g.to_full(x), Qd, Qdd, standard_gravity(), data[robot]);
        for (int a = 0; a < n; ++a) bad |= std::abs(tau[g.q_indices[static_cast<std::size_t>(a)]]) > (*lim.drive_moment)[a] * (1 + 1e-9);
      }
    }
    violations += bad ? 1 : 0;
    if (bad) ADD_FAILURE() << "trial " << trial << " exceeds a limit";
    Eigen::VectorXd x, xd, xdd;
    for (std::size_t k = 0; k < q.size(); ++k) {
      r.trajectory.evaluate(r.knot_times[static_cast<std::size_t>(jp.path.knot_of_point[k])], x, xd, xdd);
      missed += (x - q[k]).cwiseAbs().maxCoeff() > 1e-9 ? 1 : 0;
    }
    below_bound += r.duration < kinematic_lower_bound(q, lim) * (1 - 1e-12) ? 1 : 0;
  }
  EXPECT_EQ(violations, 0);
  EXPECT_EQ(missed, 0);
  EXPECT_EQ(below_bound, 0);
  EXPECT_EQ(failed, 0);
  EXPECT_GT(torque_cases, count / 5);
  EXPECT_GT(jerk_cases, 0);
  RecordProperty("paths", count);
  RecordProperty("jerk_free_paths_repaired", repaired);  // exceedances by rounding that needed a re-solve
  RecordProperty("jerk_paths_slowed_down", slowed);  // of jerk_cases: the smoothing ended with the uniform slow-down
}

TEST(TimeOptimal, TorqueLimitIsActiveAndNeverExceededByKdl) {
  // A KR 6 whose links are 2.2 times heavier (a heavy part in the gripper, or weak
  // drives): the URDF's effort limits are 1.4-2× exceeded without torque limits.
  RobotModel model = load_urdf(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  for (Link& l : model.links) {
    l.inertial.mass *= 2.2;
    l.inertial.I_Com_L *= 2.2;
  }
  const PlanningGroup g = *make_planning_group(model, "tool0");
  const int n = g.dof();
  const KDL::Chain chain = testing::to_kdl(model, g);
  KDL::ChainIdSolver_RNE kdl(chain, KDL::Vector(0, 0, -9.80665));
  Rng rng(7);
  double best_ratio = 0;
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<Eigen::VectorXd> q;
    Eigen::VectorXd x(n);
    for (int a = 0; a < n; ++a) x[a] = rng.uniform(-1, 0.5);
    for (int k = 0; k < 8; ++k) {
      for (int a = 0; a < n; ++a) {
        x[a] = std::clamp(x[a] + rng.uniform(-0.6, 0.6), g.limits.lower()[a] + 0.1, g.limits.upper()[a] - 0.1);
      }
      q.push_back(x);
    }
    PathLimits lim;
    lim.velocity = g.limits.velocity();
    lim.acceleration = Eigen::VectorXd::Constant(n, 20.0);
    lim.drive_moment = g.limits.effort();
    lim.model = &model;
    lim.group = &g;
    const JointPath path = path_through(q, lim.velocity, g.limits.lower(), g.limits.upper());
    const ToppResult r = time_optimal_parameterization(path, lim);
    if (!r.ok) continue;  // a path the arm cannot hold statically: diagnosed, skipped
    PathLimits free = lim;
    free.drive_moment.reset();
    const ToppResult unlimited = time_optimal_parameterization(path, free);
    double ratio = 0, unlimited_ratio = 0;
    const int samples = 20000;
    for (const ToppResult* res : {&r, &unlimited}) {
      Eigen::VectorXd qq, qd, qdd;
      for (int i = 0; i <= samples; ++i) {
        res->trajectory.evaluate(res->duration * i / samples, qq, qd, qdd);
        KDL::JntArray kq(static_cast<unsigned>(n)), kqd(static_cast<unsigned>(n)), kqdd(static_cast<unsigned>(n)),
            tau(static_cast<unsigned>(n));
        for (int a = 0; a < n; ++a) {
          kq(static_cast<unsigned>(a)) = qq[a];
          kqd(static_cast<unsigned>(a)) = qd[a];
          kqdd(static_cast<unsigned>(a)) = qdd[a];
        }
        KDL::Wrenches wrenches(chain.getNrOfSegments(), KDL::Wrench::Zero());
        ASSERT_GE(kdl.CartToJnt(kq, kqd, kqdd, wrenches, tau), 0);
        for (int a = 0; a < n; ++a) {
          const double rr = std::abs(tau(static_cast<unsigned>(a))) / g.limits.effort()[a];
          (res == &r ? ratio : unlimited_ratio) = std::max(res == &r ? ratio : unlimited_ratio, rr);
        }
      }
    }
    EXPECT_LE(ratio, 1 + 1e-9) << "trial " << trial;
    EXPECT_GE(r.duration, unlimited.duration - 1e-12);
    if (unlimited_ratio > 1.2) best_ratio = std::max(best_ratio, ratio);
  }
  // The torque limit is active: some path uses a drive to ≥ 99 % of its limit.
  EXPECT_GE(best_ratio, 0.99);
  RecordProperty("best_torque_ratio", std::to_string(best_ratio));
}

TEST(TimeOptimal, TorqueLimitsSettleOnALongDensePath) {
  // A seam: 60 knots 0.01 rad apart on A1, drive moments the only dynamic limit. The drives
  // limit a long acceleration phase over hundreds of grid stages; the lazy constraints
  // must reach all of them in a few solves (a fixed neighbourhood walked it a few stages
  // per solve and gave up), with no uniform slow-down and within the limits by KDL.
  RobotModel model = load_urdf(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  const PlanningGroup g = *make_planning_group(model, "tool0");
  const int n = g.dof();
  std::vector<Eigen::VectorXd> q;
  Eigen::VectorXd x(n);
  x << 0.3, -1.2, 1.0, 0.2, 0.6, -0.4;
  for (int k = 0; k < 60; ++k) {
    q.push_back(x);
    x[0] += 0.01;  // A1 only: about the vertical axis, no static moment
  }
  PathLimits lim;
  lim.velocity = g.limits.velocity();
  lim.drive_moment = g.limits.effort();
  (*lim.drive_moment)[0] = 2.0;  // a weak A1: far below the kinematic optimum
  lim.model = &model;
  lim.group = &g;
  const JointPath path = path_through(q, lim.velocity, g.limits.lower(), g.limits.upper());
  const ToppResult r = time_optimal_parameterization(path, lim);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LE(r.details.solves, 40);
  EXPECT_EQ(r.details.slowdown, 1.0);
  const KDL::Chain chain = testing::to_kdl(model, g);
  KDL::ChainIdSolver_RNE kdl(chain, KDL::Vector(0, 0, -9.80665));
  double ratio = 0;
  Eigen::VectorXd qq, qd, qdd;
  for (int i = 0; i <= 20000; ++i) {
    r.trajectory.evaluate(r.duration * i / 20000, qq, qd, qdd);
    KDL::JntArray kq(static_cast<unsigned>(n)), kqd(static_cast<unsigned>(n)), kqdd(static_cast<unsigned>(n)), tau(static_cast<unsigned>(n));
    for (int a = 0; a < n; ++a) {
      kq(static_cast<unsigned>(a)) = qq[a];
      kqd(static_cast<unsigned>(a)) = qd[a];
      kqdd(static_cast<unsigned>(a)) = qdd[a];
    }
    KDL::Wrenches wrenches(chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(kdl.CartToJnt(kq, kqd, kqdd, wrenches, tau), 0);
    for (int a = 0; a < n; ++a) ratio = std::max(ratio, std::abs(tau(static_cast<unsigned>(a))) / (*lim.drive_moment)[a]);
  }
  EXPECT_LE(ratio, 1 + 1e-9);
  EXPECT_GE(ratio, 0.9);  // the drives are what limits the motion
  RecordProperty("solves", std::to_string(r.details.solves));
}

TEST(TimeOptimal, GravityBeyondADriveIsDiagnosed) {
  RobotModel model = load_urdf(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  const PlanningGroup g = *make_planning_group(model, "tool0");
  PathLimits lim;
  lim.velocity = g.limits.velocity();
  lim.acceleration = Eigen::VectorXd::Constant(6, 10.0);
  lim.drive_moment = g.limits.effort();
  (*lim.drive_moment)[1] = 1.0;  // A2 cannot hold the arm stretched out
  lim.model = &model;
  lim.group = &g;
  Eigen::VectorXd a(6), b(6);
  a << 0, -1.2, 0.5, 0, 0.3, 0;
  b << 0.5, -1.0, 0.3, 0.2, 0.4, 0.1;
  const JointPath path = path_through({a, b}, lim.velocity, g.limits.lower(), g.limits.upper());
  const ToppResult r = time_optimal_parameterization(path, lim);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failure, ToppFailure::kHoldingTorque);
  EXPECT_NE(r.message.find("joint 2"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("against gravity"), std::string::npos) << r.message;
}

TEST(TimeOptimal, JerkLimitsHoldExactlyAndCostAStatedTime) {
  const JointPath path = paper_joint_path();
  PathLimits lim;
  lim.velocity = Eigen::VectorXd::Ones(4);
  lim.acceleration = Eigen::VectorXd::Constant(4, 2.0);
  double previous = 0;
  for (double J : {100.0, 20.0}) {
    lim.jerk = Eigen::VectorXd::Constant(4, J);
    const ToppResult r = time_optimal_parameterization(path, lim);
    ASSERT_TRUE(r.ok) << r.message;
    const DerivativeMaxima m = derivative_maxima(r.trajectory);
    EXPECT_LE(m.jerk.maxCoeff(), J * (1 + 1e-9));
    EXPECT_LE(m.acceleration.maxCoeff(), 2 * (1 + 1e-9));
    EXPECT_LE(m.velocity.maxCoeff(), 1 + 1e-9);
    EXPECT_TRUE(m.acceleration_continuous);
    const Dense d = dense_ratios(r.trajectory, lim, 20);
    EXPECT_LE(d.jerk, 1 + 1e-9);
    // The cost against the jerk-free optimum: positive, and more for a lower limit.
    EXPECT_GT(r.duration, r.details.jerk_free_duration);
    EXPECT_GT(r.duration, previous);
    previous = r.duration;
    // At rest with zero acceleration at both ends.
    Eigen::VectorXd q, qd, qdd;
    r.trajectory.evaluate(0, q, qd, qdd);
    EXPECT_LT(qd.cwiseAbs().maxCoeff() + qdd.cwiseAbs().maxCoeff(), 1e-12);
    r.trajectory.evaluate(r.duration, q, qd, qdd);
    EXPECT_LT(qd.cwiseAbs().maxCoeff() + qdd.cwiseAbs().maxCoeff(), 1e-9);
    RecordProperty("jerk_" + std::to_string(static_cast<int>(J)) + "_cost",
                   std::to_string(r.duration / r.details.jerk_free_duration - 1));
  }
}

TEST(TimeOptimal, DegeneratePaths) {
  PathLimits lim;
  lim.velocity = Eigen::VectorXd::Ones(2);
  lim.acceleration = Eigen::VectorXd::Constant(2, 3.0);
  const Eigen::VectorXd inf = Eigen::VectorXd::Constant(2, HUGE_VAL);
  // A joint standing still all along.
  {
    const JointPath p = path_through({Eigen::Vector2d(0, 0.5), Eigen::Vector2d(1, 0.5), Eigen::Vector2d(2, 0.5)},
                                     lim.velocity, -inf, inf);
    const ToppResult r = time_optimal_parameterization(p, lim);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.max_velocity[1], 0.0);
    // One joint, 2 rad at v = 1, a = 3: rest to rest at least 2 + 1/3 s.
    EXPECT_GE(r.duration, 2.0 + 1.0 / 3.0 - 1e-9);
    EXPECT_LE(r.duration, 2.0 + 1.0 / 3.0 + 0.02);
  }
  // A support point where q'(s) = 0 for every joint (the path turns back there).
  {
    const JointPath p = path_through({Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 0)},
                                     lim.velocity, -inf, inf);
    Eigen::VectorXd x, dx, ddx;
    p.evaluate(p.s[1], x, dx, ddx);
    ASSERT_LT(dx.cwiseAbs().maxCoeff(), 1e-12);
    const ToppResult r = time_optimal_parameterization(p, lim);
    ASSERT_TRUE(r.ok) << r.message;
    const DerivativeMaxima m = derivative_maxima(r.trajectory);
    EXPECT_LE(m.velocity.maxCoeff(), 1 + 1e-9);
    EXPECT_LE(m.acceleration.maxCoeff(), 3 * (1 + 1e-9));
    for (double c : r.trajectory.coefficients) ASSERT_TRUE(std::isfinite(c));
  }
  // A single point: nothing to traverse.
  {
    const JointPath p = path_through({Eigen::Vector2d(0.3, 0.1)}, lim.velocity, -inf, inf);
    const ToppResult r = time_optimal_parameterization(p, lim);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.duration, 0.0);
    Eigen::VectorXd q, qd, qdd;
    r.trajectory.evaluate(0, q, qd, qdd);
    EXPECT_EQ(q, Eigen::Vector2d(0.3, 0.1));
  }
  // The maximum velocity curve touched at a switching point: a path whose velocity
  // limit dips sharply in the middle (a fast joint turning), so the profile must brake
  // to exactly that point and accelerate again.
  {
    const JointPath p = path_through({Eigen::Vector2d(0, 0), Eigen::Vector2d(1.5, 0.05), Eigen::Vector2d(1.6, 1.5),
                                      Eigen::Vector2d(3, 1.6)},
                                     lim.velocity, -inf, inf);
    const ToppResult r = time_optimal_parameterization(p, lim);
    ASSERT_TRUE(r.ok);
    const DerivativeMaxima m = derivative_maxima(r.trajectory);
    EXPECT_LE(m.velocity.maxCoeff(), 1 + 1e-9);
    EXPECT_LE(m.acceleration.maxCoeff(), 3 * (1 + 1e-9));
    // Somewhere the profile meets the maximum velocity curve.
    double closest = HUGE_VAL;
    for (std::size_t j = 1; j + 1 < r.details.phase.s.size(); ++j) closest = std::min(closest, r.details.phase.sd_max[j] - r.details.phase.sd[j]);
    EXPECT_LT(closest, 1e-6);
  }
}

TEST(TimeOptimal, OutputPeriodGivesAWholeNumberOfPeriods) {
  const JointPath path = paper_joint_path();
  PathLimits lim;
  lim.velocity = Eigen::VectorXd::Ones(4);
  lim.acceleration = Eigen::VectorXd::Constant(4, 2.0);
  ToppOptions o;
  o.period = 0.008;
  const ToppResult r = time_optimal_parameterization(path, lim, o);
  ASSERT_TRUE(r.ok);
  const double periods = r.duration / 0.008;
  EXPECT_NEAR(periods, std::round(periods), 1e-9);
  EXPECT_EQ(r.trajectory.duration(), r.duration);
  const ToppResult free = time_optimal_parameterization(path, lim);
  EXPECT_GE(r.duration, free.duration);
  EXPECT_LT(r.duration, free.duration + 0.008);
  EXPECT_LE(derivative_maxima(r.trajectory).acceleration.maxCoeff(), 2 * (1 + 1e-9));
}

}  // namespace
}  // namespace cellplan
