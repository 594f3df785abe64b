// Dynamics: the Lagrange form (4.1) against RNEA, against KDL, against finite
// differences, and against the paper's printed closed form (Bild 14).
#include "cellplan/dynamics.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include "cellplan/forward_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/urdf_loader.h"
#include "kdl_support.h"
#include "test_support.h"

namespace cellplan {
namespace {

/// Six joints of every movable type, tilted axes, offset centres of mass and full
/// inertia tensors (with products of inertia), so no term is trivially zero.
const char* kMassiveRobot = R"(<?xml version="1.0"?>
<robot name="massive6">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="100"/></joint>
  <link name="l1"><inertial><origin xyz="0.02 0.01 0.15" rpy="0.1 0 0"/><mass value="4"/>
    <inertia ixx="0.05" ixy="0.002" ixz="-0.001" iyy="0.04" iyz="0.003" izz="0.02"/></inertial></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.3" rpy="0.2 0.1 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" velocity="2" effort="100"/></joint>
  <link name="l2"><inertial><origin xyz="0.15 0 0.01" rpy="0 0.2 0"/><mass value="3"/>
    <inertia ixx="0.01" ixy="0.001" ixz="0.0005" iyy="0.03" iyz="-0.0007" izz="0.03"/></inertial></link>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0" rpy="0 0 0.4"/><axis xyz="1 0.2 0"/>
    <limit lower="-0.2" upper="0.2" velocity="0.5" effort="300"/></joint>
  <link name="l3"><inertial><origin xyz="0.05 0.02 0" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.004" ixy="0" ixz="0.0003" iyy="0.006" iyz="0" izz="0.005"/></inertial></link>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" velocity="3" effort="20"/></joint>
  <link name="l4"><inertial><origin xyz="0.03 0 0.01" rpy="0 0 0"/><mass value="1"/>
    <inertia ixx="0.001" ixy="0.0001" ixz="0" iyy="0.002" iyz="0.0001" izz="0.002"/></inertial></link>
  <joint name="fix" type="fixed"><parent link="l4"/><child link="l4b"/>
    <origin xyz="0.05 0.01 0" rpy="0.3 -0.2 0.1"/></joint>
  <link name="l4b"><inertial><origin xyz="0.01 0 0" rpy="0 0 0"/><mass value="0.4"/>
    <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/></inertial></link>
  <joint name="j5" type="continuous"><parent link="l4b"/><child link="l5"/>
    <origin xyz="0.04 0 0" rpy="0 0 0"/><axis xyz="0 0.6 0.8"/>
    <limit velocity="3" effort="10"/></joint>
  <link name="l5"><inertial><origin xyz="0.02 0.01 0.02" rpy="0 0 0"/><mass value="0.5"/>
    <inertia ixx="0.0003" ixy="0.00002" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/></inertial></link>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="tool"/>
    <origin xyz="0.05 0 0.02" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="3" effort="10"/></joint>
  <link name="tool"><inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="0.3"/>
    <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/></inertial></link>
</robot>)";

const RobotModel& massive() {
  static const RobotModel m = parse_urdf(kMassiveRobot, "/tmp/massive6.urdf");
  return m;
}

struct State {
  Eigen::VectorXd q, qd, qdd;
};
State random_state(int n, Rng& rng) {
  State s{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int a = 0; a < n; ++a) {
    s.q[a] = rng.uniform(-0.2, 0.2) + (a == 2 ? 0.0 : rng.uniform(-2.5, 2.5));
    s.qd[a] = rng.uniform(-2, 2);
    s.qdd[a] = rng.uniform(-5, 5);
  }
  return s;
}

std::vector<const RobotModel*> robots() { return {&massive(), &testing::paper_cell().robot}; }

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  Rng rng(1);
  for (const RobotModel* m : robots()) {
    for (int trial = 0; trial < 100; ++trial) {
      const State s = random_state(m->dof, rng);
      const Eigen::MatrixXd g = mass_matrix(*m, s.q);
      EXPECT_LT((g - g.transpose()).cwiseAbs().maxCoeff(), 1e-15);
      EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(g).info(), Eigen::Success);
      EXPECT_LT((lagrange_terms(*m, s.q, standard_gravity()).metric - g).cwiseAbs().maxCoeff(), 1e-15);
    }
  }
}

TEST(Dynamics, MetricDerivativesAndChristoffelSymbolsMatchFiniteDifferences) {
  Rng rng(2);
  const double h = 1e-6;
  for (const RobotModel* m : robots()) {
    const int n = m->dof;
    for (int trial = 0; trial < 20; ++trial) {
      const State s = random_state(n, rng);
      const LagrangeTerms L = lagrange_terms(*m, s.q, standard_gravity());
      std::vector<Eigen::MatrixXd> fd(static_cast<std::size_t>(n));
      for (int c = 0; c < n; ++c) {
        Eigen::VectorXd qp = s.q, qm = s.q;
        qp[c] += h;
        qm[c] -= h;
        fd[static_cast<std::size_t>(c)] = (mass_matrix(*m, qp) - mass_matrix(*m, qm)) / (2 * h);
        EXPECT_LT((L.metric_derivative[static_cast<std::size_t>(c)] - fd[static_cast<std::size_t>(c)]).cwiseAbs().maxCoeff(), 1e-8)
            << "∂_" << c << " g";
      }
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          for (int c = 0; c < n; ++c) {
            const double gamma = 0.5 * (fd[static_cast<std::size_t>(b)](a, c) + fd[static_cast<std::size_t>(c)](a, b) -
                                        fd[static_cast<std::size_t>(a)](b, c));
            EXPECT_NEAR(L.christoffel[static_cast<std::size_t>(a)](b, c), gamma, 1e-8);
          }
        }
      }
      // y_a = −∂V/∂q_a with the potential V = −Σ_k m_k g·X_k.
      auto potential = [&](const Eigen::VectorXd& q) {
        KinematicsData kin(*m);
        forward_kinematics(*m, q, kin);
        double V = 0;
        for (std::size_t l = 0; l < m->links.size(); ++l) {
          V -= m->links[l].inertial.mass * standard_gravity().dot(kin.X_WL[l] * m->links[l].inertial.p_LCom);
        }
        return V;
      };
      for (int a = 0; a < n; ++a) {
        Eigen::VectorXd qp = s.q, qm = s.q;
        qp[a] += h;
        qm[a] -= h;
        EXPECT_NEAR(L.gravity_force[a], -(potential(qp) - potential(qm)) / (2 * h), 1e-7);
      }
    }
  }
}

TEST(Dynamics, LagrangeFormEqualsRecursiveNewtonEuler) {
  Rng rng(3);
  for (const RobotModel* m : robots()) {
    RneaData data(*m);
    for (int trial = 0; trial < 200; ++trial) {
      const State s = random_state(m->dof, rng);
      const Eigen::VectorXd lag = inverse_dynamics_lagrange(*m, s.q, s.qd, s.qdd, standard_gravity());
      const Eigen::VectorXd rnea = inverse_dynamics_rnea(*m, s.q, s.qd, s.qdd, standard_gravity(), data);
      EXPECT_LT((lag - rnea).cwiseAbs().maxCoeff(), 1e-9) << "lagrange " << lag.transpose() << "\nrnea     " << rnea.transpose();
    }
  }
}

TEST(Dynamics, AgreesWithKdlChainIdSolverRne) {
  Rng rng(4);
  for (const RobotModel* m : robots()) {
    const std::string tool = m == &massive() ? "tool" : "tip";
    const PlanningGroup g = *make_planning_group(*m, tool);
    ASSERT_EQ(g.dof(), m->dof);
    ASSERT_EQ(m->links[static_cast<std::size_t>(m->root_link)].inertial.mass, 0.0);  // KDL's base carries no mass
    const KDL::Chain chain = testing::to_kdl(*m, g);
    const Eigen::Vector3d grav = standard_gravity();
    KDL::ChainIdSolver_RNE solver(chain, KDL::Vector(grav.x(), grav.y(), grav.z()));
    RneaData data(*m);
    const int n = m->dof;
    for (int trial = 0; trial < 200; ++trial) {
      const State s = random_state(n, rng);
      KDL::JntArray q(static_cast<unsigned>(n)), qd(static_cast<unsigned>(n)), qdd(static_cast<unsigned>(n)), tau(static_cast<unsigned>(n));
      for (int a = 0; a < n; ++a) {
        q(static_cast<unsigned>(a)) = s.q[a];
        qd(static_cast<unsigned>(a)) = s.qd[a];
        qdd(static_cast<unsigned>(a)) = s.qdd[a];
      }
      KDL::Wrenches wrenches(chain.getNrOfSegments(), KDL::Wrench::Zero());  // one per segment
      ASSERT_GE(solver.CartToJnt(q, qd, qdd, wrenches, tau), 0);
      const Eigen::VectorXd ours = inverse_dynamics_rnea(*m, s.q, s.qd, s.qdd, grav, data);
      const Eigen::VectorXd lag = inverse_dynamics_lagrange(*m, s.q, s.qd, s.qdd, grav);
      for (int a = 0; a < n; ++a) {
        EXPECT_NEAR(ours[a], tau(static_cast<unsigned>(a)), 1e-9) << "joint " << a;
        EXPECT_NEAR(lag[a], tau(static_cast<unsigned>(a)), 1e-9) << "joint " << a;
      }
    }
  }
}

// Bild 14: the subsystem column (body 1) + upper arm (body 2) of the paper's arm,
// printed in closed form by LAGRANGE. TH(k,i,j) are the Binet inertia tensor
// coordinates ϑ_ij = ½ Θ_rr δ_ij − Θ_ij of body k about its centre of mass, C the
// upper arm's length (its centre of mass at C/2), M(2) its mass, GE = g:
//   G(1,1) = TH(2,1,1)+TH(2,2,2)+TH(1,1,1)+TH(1,2,2) − sin²q2 TH(2,1,1)
//            + sin²q2 TH(2,3,3) − ¼ sin²q2 C² M(2) + ¼ C² M(2)
//   G(2,2) = TH(2,1,1) + TH(2,3,3) + ¼ C² M(2)
//   GAM(1,2,1) = −cos q2 sin q2 (TH(2,1,1) − TH(2,3,3) + ¼ C² M(2)) = −GAM(2,1,1)
//   KU(1) = MO(1),  KU(2) = MO(2) − ½ cos q2 C GE M(2)
TEST(Dynamics, ReproducesTheClosedFormOfBild14) {
  const double A = 0.45, C = 0.3, m1 = 8.0, m2 = 3.0, g = 9.81;
  const Eigen::Vector3d theta1(0.142, 0.131, 0.0144), theta2(0.0021, 0.0236, 0.0229);  // Θ_11, Θ_22, Θ_33
  auto binet = [](const Eigen::Vector3d& T, int i) { return 0.5 * T.sum() - T[i]; };
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="bild14">
  <link name="base"/>
  <joint name="q1" type="revolute"><parent link="base"/><child link="column"/><axis xyz="0 0 1"/>
    <limit lower="-7" upper="7" velocity="1" effort="1"/></joint>
  <link name="column"><inertial><origin xyz="0 0 )" + std::to_string(A / 2) + R"("/><mass value=")" + std::to_string(m1) + R"("/>
    <inertia ixx=")" + std::to_string(theta1[0]) + R"(" ixy="0" ixz="0" iyy=")" + std::to_string(theta1[1]) + R"(" iyz="0" izz=")" + std::to_string(theta1[2]) + R"("/></inertial></link>
  <joint name="q2" type="revolute"><parent link="column"/><child link="upper_arm"/>
    <origin xyz="0 0 )" + std::to_string(A) + R"("/><axis xyz="0 -1 0"/>
    <limit lower="-7" upper="7" velocity="1" effort="1"/></joint>
  <link name="upper_arm"><inertial><origin xyz=")" + std::to_string(C / 2) + R"( 0 0"/><mass value=")" + std::to_string(m2) + R"("/>
    <inertia ixx=")" + std::to_string(theta2[0]) + R"(" ixy="0" ixz="0" iyy=")" + std::to_string(theta2[1]) + R"(" iyz="0" izz=")" + std::to_string(theta2[2]) + R"("/></inertial></link>
</robot>)";
  const RobotModel m = parse_urdf(urdf, "/tmp/bild14.urdf");
  const double TH111 = binet(theta1, 0), TH122 = binet(theta1, 1);
  const double TH211 = binet(theta2, 0), TH222 = binet(theta2, 1), TH233 = binet(theta2, 2);
  Rng rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Vector2d q(rng.uniform(-3, 3), rng.uniform(-1.5, 1.5));
    const LagrangeTerms L = lagrange_terms(m, q, Eigen::Vector3d(0, 0, -g));
    const double s = std::sin(q[1]), c = std::cos(q[1]);
    const double G11 = TH211 + TH222 + TH111 + TH122 - s * s * TH211 + s * s * TH233 - 0.25 * s * s * C * C * m2 + 0.25 * C * C * m2;
    const double G22 = TH211 + TH233 + 0.25 * C * C * m2;
    const double GAM121 = -c * s * TH211 + c * s * TH233 - 0.25 * c * s * C * C * m2;
    EXPECT_NEAR(L.metric(0, 0), G11, 1e-12);
    EXPECT_NEAR(L.metric(1, 1), G22, 1e-12);
    EXPECT_NEAR(L.metric(0, 1), 0.0, 1e-12);
    EXPECT_NEAR(L.christoffel[0](1, 0), GAM121, 1e-12);  // Γ_121
    EXPECT_NEAR(L.christoffel[0](0, 1), GAM121, 1e-12);  // symmetric in b, c
    EXPECT_NEAR(L.christoffel[1](0, 0), -GAM121, 1e-12); // Γ_211
    EXPECT_NEAR(L.christoffel[1](1, 1), 0.0, 1e-12);
    // KU(a) − MO(a): the generalized gravity forces y_a.
    EXPECT_NEAR(L.gravity_force[0], 0.0, 1e-12);
    EXPECT_NEAR(L.gravity_force[1], -0.5 * c * C * g * m2, 1e-12);
  }
}

}  // namespace
}  // namespace cellplan
