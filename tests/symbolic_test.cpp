// LAGRANGE formal-analytic: the closed-form model against the paper's printouts
// (Bild 9, Bild 14), against the numeric implementation, and the generated code.
#include "cellplan/elmo.h"
#include "cellplan/symbolic_model.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/dynamics.h"
#include "cellplan/error.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/generated_kinematics.h"
#include "cellplan/random.h"
#include "cellplan/urdf_loader.h"
#include "test_support.h"

namespace cellplan {
namespace {

using GiNaC::cos;
using GiNaC::ex;
using GiNaC::sin;
using GiNaC::symbol;

symbol param(const SymbolicModel& m, const std::string& name) {
  for (const auto& [s, v] : m.parameters) {
    if (s.get_name() == name) return s;
  }
  throw std::runtime_error("no parameter " + name);
}

bool same(const ex& a, const ex& b) { return trig_simplify(a - b).is_zero(); }

// Bild 14: column (body 1) and upper arm (body 2) with the deviation moments neglected.
TEST(Symbolic, Bild14MetricChristoffelAndForcesEqualThePrintout) {
  const RobotModel model = parse_urdf(R"(<?xml version="1.0"?>
<robot name="bild14"><link name="base"/>
  <joint name="q1" type="revolute"><parent link="base"/><child link="column"/><axis xyz="0 0 1"/>
    <limit lower="-7" upper="7" velocity="1" effort="1"/></joint>
  <link name="column"><inertial><origin xyz="0 0 0.225"/><mass value="8"/>
    <inertia ixx="0.14" ixy="0" ixz="0" iyy="0.13" iyz="0" izz="0.014"/></inertial></link>
  <joint name="q2" type="revolute"><parent link="column"/><child link="upper_arm"/><origin xyz="0 0 0.45"/><axis xyz="0 -1 0"/>
    <limit lower="-7" upper="7" velocity="1" effort="1"/></joint>
  <link name="upper_arm"><inertial><origin xyz="0.15 0 0"/><mass value="3"/>
    <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.023" iyz="0" izz="0.022"/></inertial></link>
</robot>)", "/tmp/bild14.urdf");
  const PlanningGroup group = *make_planning_group(model, "upper_arm");
  SymbolicOptions opt;
  opt.symbols = true;
  const SymbolicModel m = symbolic_model(model, group, opt);
  const ex q2 = m.q[1];
  // The paper's names: TH(k,i,j) Binet tensor, C the upper arm's length (centre of mass at
  // C/2), M(2) its mass, GE gravity.
  auto TH = [&](const std::string& link, int i) {
    const ex xx = param(m, "I_" + link + "_xx"), yy = param(m, "I_" + link + "_yy"), zz = param(m, "I_" + link + "_zz");
    const ex tr = xx + yy + zz;
    return tr / 2 - (i == 1 ? xx : i == 2 ? yy : zz);
  };
  const ex C = 2 * param(m, "c_upper_arm_x"), M2 = param(m, "m_upper_arm"), GE = m.g;
  const ex G11 = TH("upper_arm", 1) + TH("upper_arm", 2) + TH("column", 1) + TH("column", 2) -
                 GiNaC::pow(sin(q2), 2) * TH("upper_arm", 1) + GiNaC::pow(sin(q2), 2) * TH("upper_arm", 3) -
                 ex(1) / 4 * GiNaC::pow(sin(q2), 2) * C * C * M2 + ex(1) / 4 * C * C * M2;
  const ex G22 = TH("upper_arm", 1) + TH("upper_arm", 3) + ex(1) / 4 * C * C * M2;
  const ex GAM121 = -cos(q2) * sin(q2) * TH("upper_arm", 1) + cos(q2) * sin(q2) * TH("upper_arm", 3) -
                    ex(1) / 4 * cos(q2) * sin(q2) * C * C * M2;
  const ex GAM211 = cos(q2) * sin(q2) * TH("upper_arm", 1) - cos(q2) * sin(q2) * TH("upper_arm", 3) +
                    ex(1) / 4 * cos(q2) * sin(q2) * C * C * M2;
  EXPECT_TRUE(same(m.metric(0, 0), G11)) << m.metric(0, 0);
  EXPECT_TRUE(same(m.metric(1, 1), G22)) << m.metric(1, 1);
  EXPECT_TRUE(m.metric(0, 1).is_zero());
  EXPECT_TRUE(same(m.christoffel[0](1, 0), GAM121)) << m.christoffel[0](1, 0);
  EXPECT_TRUE(same(m.christoffel[1](0, 0), GAM211)) << m.christoffel[1](0, 0);
  // KU(1) = MO(1), KU(2) = MO(2) − ½ cos q2 C GE M(2): the gravity parts.
  EXPECT_TRUE(m.gravity(0, 0).is_zero()) << m.gravity(0, 0);
  EXPECT_TRUE(same(m.gravity(1, 0), -ex(1) / 2 * cos(q2) * C * GE * M2)) << m.gravity(1, 0);
}

// Bild 9: goal function F and Jacobian of the three-axis positioning chain (column
// height A, lateral offset B, links C and D).
TEST(Symbolic, Bild9GoalFunctionAndJacobianEqualThePrintout) {
  const RobotModel model = parse_urdf(R"(<?xml version="1.0"?>
<robot name="bild9"><link name="base"/>
  <joint name="Q1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-7" upper="7" velocity="1" effort="1"/></joint><link name="l1"/>
  <joint name="Q2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0.1 0.5"/><axis xyz="0 -1 0"/>
    <limit lower="-7" upper="7" velocity="1" effort="1"/></joint><link name="l2"/>
  <joint name="Q3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-7" upper="7" velocity="1" effort="1"/></joint><link name="l3"/>
  <joint name="P" type="fixed"><parent link="l3"/><child link="p"/><origin xyz="0.2 0 0"/></joint><link name="p"/>
</robot>)", "/tmp/bild9.urdf");
  SymbolicOptions opt;
  opt.symbols = true;
  opt.dynamics = false;
  const SymbolicModel m = symbolic_model(model, *make_planning_group(model, "p"), opt);
  const symbol A("A"), B("B"), C("C"), D("D");
  GiNaC::exmap rename{{param(m, "Q2_z"), A}, {param(m, "Q2_y"), B}, {param(m, "Q3_x"), C}, {param(m, "P_x"), D}};
  const ex Q1 = m.q[0], Q2 = m.q[1], Q3 = m.q[2];
  const symbol X1("X1"), X2("X2"), X3("X3");
  const ex f1 = cos(Q1) * cos(Q2) * C - sin(Q1) * B + (-cos(Q1) * sin(Q2) * sin(Q3) + cos(Q1) * cos(Q2) * cos(Q3)) * D;
  const ex f2 = cos(Q2) * sin(Q1) * C + cos(Q1) * B + (-sin(Q1) * sin(Q2) * sin(Q3) + cos(Q2) * cos(Q3) * sin(Q1)) * D;
  const ex f3 = A + sin(Q2) * C + (cos(Q2) * sin(Q3) + cos(Q3) * sin(Q2)) * D;
  // F as printed: (X(1) − …)² + (X(2) − …)² + (−A + X(3) − …)².
  const ex F_printed = GiNaC::pow(X1 - f1, 2) + GiNaC::pow(X2 - f2, 2) + GiNaC::pow(X3 - f3, 2);
  const ex F = goal_function(m, false).subs(rename);
  // goal_function creates its own X symbols; match them by name.
  GiNaC::exmap xs;
  for (const char* name : {"X1", "X2", "X3"}) {
    GiNaC::lst syms;
    for (GiNaC::const_preorder_iterator it = F.preorder_begin(); it != F.preorder_end(); ++it) {
      if (GiNaC::is_a<symbol>(*it) && GiNaC::ex_to<symbol>(*it).get_name() == name) xs[*it] = name == std::string("X1") ? X1 : name == std::string("X2") ? X2 : X3;
    }
  }
  EXPECT_TRUE(same(F.subs(xs), F_printed));
  const ex J_printed[3][3] = {
      {-cos(Q2) * sin(Q1) * C - cos(Q1) * B + (sin(Q1) * sin(Q2) * sin(Q3) - cos(Q2) * cos(Q3) * sin(Q1)) * D,
       -cos(Q1) * sin(Q2) * C + (-cos(Q1) * cos(Q2) * sin(Q3) - cos(Q1) * cos(Q3) * sin(Q2)) * D,
       (-cos(Q1) * cos(Q2) * sin(Q3) - cos(Q1) * cos(Q3) * sin(Q2)) * D},
      {cos(Q1) * cos(Q2) * C - sin(Q1) * B + (-cos(Q1) * sin(Q2) * sin(Q3) + cos(Q1) * cos(Q2) * cos(Q3)) * D,
       -sin(Q1) * sin(Q2) * C + (-cos(Q2) * sin(Q1) * sin(Q3) - cos(Q3) * sin(Q1) * sin(Q2)) * D,
       (-cos(Q2) * sin(Q1) * sin(Q3) - cos(Q3) * sin(Q1) * sin(Q2)) * D},
      {0, cos(Q2) * C + (-sin(Q2) * sin(Q3) + cos(Q2) * cos(Q3)) * D, (-sin(Q2) * sin(Q3) + cos(Q2) * cos(Q3)) * D}};
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) EXPECT_TRUE(same(m.J(i, j).subs(rename), J_printed[i][j])) << "J(" << i + 1 << "," << j + 1 << ")";
  }
}

// Symbolic and numeric agree for every cell in cells/.
TEST(Symbolic, AgreesWithTheNumericModelForEveryCell) {
  int cells = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::source_path("cells"))) {
    if (entry.path().extension() != ".yaml") continue;
    const Cell cell = load_cell(entry.path().string());
    const SymbolicModel m = symbolic_model(cell.robot, cell.group, SymbolicOptions{});
    ++cells;
    Rng rng(static_cast<std::uint64_t>(cells));
    const int n = cell.group.dof();
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::VectorXd q(n);
      for (int a = 0; a < n; ++a) q[a] = rng.uniform(cell.group.limits.lower()[a], cell.group.limits.upper()[a]);
      Pose X;
      tool_pose_and_jacobian(cell.robot, cell.group, q, X, J);
      const LagrangeTerms L = lagrange_terms(cell.robot, cell.group.to_full(q), standard_gravity());
      for (unsigned i = 0; i < 3; ++i) {
        EXPECT_NEAR(evaluate(m, m.p_WT(i, 0), q), X.translation()[i], 1e-12);
        for (unsigned j = 0; j < 3; ++j) EXPECT_NEAR(evaluate(m, m.R_WT(i, j), q), X.linear()(i, j), 1e-12);
      }
      for (unsigned i = 0; i < 6; ++i) {
        for (int a = 0; a < n; ++a) EXPECT_NEAR(evaluate(m, m.J(i, static_cast<unsigned>(a)), q), J(i, a), 1e-12);
      }
      for (int a = 0; a < n; ++a) {
        const auto ua = static_cast<unsigned>(a);
        EXPECT_NEAR(evaluate(m, m.gravity(ua, 0), q), L.gravity_force[a], 1e-11);
        for (int b = 0; b < n; ++b) {
          const auto ub = static_cast<unsigned>(b);
          EXPECT_NEAR(evaluate(m, m.metric(ua, ub), q), L.metric(a, b), 1e-12);
          for (int c = 0; c < n; ++c) {
            EXPECT_NEAR(evaluate(m, m.christoffel[ua](ub, static_cast<unsigned>(c)), q),
                        L.christoffel[static_cast<std::size_t>(a)](b, c), 1e-12);
          }
        }
      }
    }
  }
  EXPECT_GE(cells, 4);
}

using testing::read_file;

TEST(GeneratedCode, IsUpToDate) {
  const Cell& cell = testing::paper_cell();
  const std::string fresh = equations_cpp(symbolic_model(cell.robot, cell.group, SymbolicOptions{}), "paper_arm");
  EXPECT_EQ(fresh, read_file(testing::source_path("src/generated/paper_arm.cpp")))
      << "regenerate: build/cellplan equations cells/paper_pick_place.yaml --format cpp --name paper_arm > src/generated/paper_arm.cpp";
}

TEST(GeneratedCode, EqualsTheGenericImplementation) {
  const Cell& cell = testing::paper_cell();
  const GeneratedKinematics* g = find_generated_kinematics("paper_arm", "tip");
  ASSERT_NE(g, nullptr);
  ASSERT_EQ(g->dof, 4);
  Rng rng(9);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 4);
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::VectorXd q(4);
    for (int a = 0; a < 4; ++a) q[a] = rng.uniform(-4, 7);
    Pose X;
    tool_pose_and_jacobian(cell.robot, cell.group, q, X, J);
    double p[3], R[9], Jg[24], M[16], G[64], Q[4];
    g->tool_pose_jacobian(q.data(), p, R, Jg);
    g->mass_matrix(q.data(), M);
    g->christoffel(q.data(), G);
    g->gravity(q.data(), Q);
    const LagrangeTerms L = lagrange_terms(cell.robot, q, standard_gravity());
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(p[i], X.translation()[i], 1e-12);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(R[3 * i + j], X.linear()(i, j), 1e-12);
    }
    for (int a = 0; a < 4; ++a) {
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(Jg[6 * a + i], J(i, a), 1e-12);
      EXPECT_NEAR(Q[a], L.gravity_force[a], 1e-12);
      for (int b = 0; b < 4; ++b) {
        EXPECT_NEAR(M[4 * a + b], L.metric(a, b), 1e-12);
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(G[(a * 4 + b) * 4 + c], L.christoffel[static_cast<std::size_t>(a)](b, c), 1e-12);
      }
    }
  }
}

TEST(GeneratedCode, SelectedAsTheKinematicsBackend) {
  std::string text = read_file(testing::source_path("cells/paper_pick_place.yaml"));
  const std::string dir = testing::make_temp_dir();
  auto rep = [&](const std::string& from, const std::string& to) { text.replace(text.find(from), from.size(), to); };
  rep("urdf: robots/paper_arm.urdf", "urdf: " + testing::source_path("cells/robots/paper_arm.urdf"));
  rep("mesh: ../meshes/tray.stl", "mesh: " + testing::source_path("meshes/tray.stl"));
  rep("mesh: ../meshes/obstacle.stl", "mesh: " + testing::source_path("meshes/obstacle.stl"));
  rep("  seed: 1\n", "  seed: 1\n  kinematics: generated\n");
  std::ofstream(dir + "/gen.yaml") << text;
  const Cell fast = load_cell(dir + "/gen.yaml");
  ASSERT_NE(fast.group.generated, nullptr);
  const Cell& slow = testing::paper_cell();
  const auto a = elmo(PlanningProblem(fast)), b = elmo(PlanningProblem(slow));
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].ik.configurations.size(), b[k].ik.configurations.size());
    for (std::size_t j = 0; j < a[k].ik.configurations.size(); ++j) {
      EXPECT_LT((a[k].ik.configurations[j].q - b[k].ik.configurations[j].q).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  // A URDF the generated code does not fit is refused.
  std::string urdf = read_file(testing::source_path("cells/robots/paper_arm.urdf"));
  for (auto pos = urdf.find("../../meshes/"); pos != std::string::npos; pos = urdf.find("../../meshes/")) {
    urdf.replace(pos, 13, testing::meshes_from_temp_dir());
  }
  urdf.replace(urdf.find(R"(<origin xyz="0 0 0.45" rpy="0 0 0"/>)"), 36, R"(<origin xyz="0 0 0.46" rpy="0 0 0"/>)");
  std::ofstream(dir + "/bent.urdf") << urdf;
  rep("urdf: " + testing::source_path("cells/robots/paper_arm.urdf"), "urdf: " + dir + "/bent.urdf");
  std::ofstream(dir + "/bent.yaml") << text;
  try {
    load_cell(dir + "/bent.yaml");
    ADD_FAILURE() << "mismatching generated code accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not match this URDF"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "planner.kinematics");
  }
}

}  // namespace
}  // namespace cellplan
