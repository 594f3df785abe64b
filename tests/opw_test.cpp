// Six-axis arms: the analytic OPW solver against the URDFs, the numeric ELMO against the
// analytic one, wrist singularities, wrong parameters, and tool-axis freedom.
#include "cellplan/opw_kinematics.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/check_report.h"
#include "cellplan/collision_scene.h"
#include "cellplan/error.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/opw_parameters_file.h"
#include "cellplan/pipeline.h"
#include "cellplan/support_curve_proposal.h"
#include "test_support.h"

namespace cellplan {
namespace {

std::string robot_cell_at(const std::string& urdf_path, const std::string& ik) {
  return "cellplan: 1\nrobot:\n  urdf: " + urdf_path + "\n  tool_link: tool0\n  ik: " + ik +
         "\ntask:\n  coordinates: cartesian\n  orientation: rpy\n  points:\n    - {x: 0.45, y: 0.0, z: 0.4, rpy: [3.14159, 0, 0]}\n";
}
std::string robot_cell(const std::string& urdf, const std::string& ik) {
  return robot_cell_at(testing::source_path("cells/robots/" + urdf), ik);
}
const char* kKukaOpw = "{solver: opw, a1: 0.025, a2: -0.035, b: 0, c1: 0.400, c2: 0.315, c3: 0.365, c4: 0.080, "
                       "offsets: [0, -1.5707963267948966, 0, 0, 0, 0], signs: [-1, 1, 1, -1, 1, -1]}";
const char* kAbbOpw = "{solver: opw, a1: 0.100, a2: -0.135, b: 0, c1: 0.615, c2: 0.705, c3: 0.755, c4: 0.085, "
                      "offsets: [0, 0, -1.5707963267948966, 0, 0, 0], signs: [1, 1, 1, 1, 1, 1]}";

Cell load_text(const std::string& name, const std::string& text) {
  static const std::string dir = testing::make_temp_dir();
  std::ofstream(dir + "/" + name) << text;
  return load_cell(dir + "/" + name);
}

std::vector<Cell> robots() {
  return {load_text("kuka.yaml", robot_cell("kuka_kr6_r700_sixx.urdf", kKukaOpw)),
          load_text("abb.yaml", robot_cell("abb_irb2400.urdf", kAbbOpw))};
}

Eigen::VectorXd random_q(const Cell& cell, Rng& rng) {
  Eigen::VectorXd q(6);
  for (int a = 0; a < 6; ++a) q[a] = rng.uniform(cell.group.limits.lower()[a], cell.group.limits.upper()[a]);
  return q;
}

/// The OPW parameters the cell's solver uses (the loader verified them on the URDF).
const OpwParameters& opw_of(const Cell& cell) {
  const auto* solver = dynamic_cast<const OpwIkSolver*>(cell.ik_solver.get());
  if (!solver) throw std::logic_error(cell.robot.name + ": ELMO's solver is " + cell.ik_solver->name() + ", not opw");
  return solver->parameters();
}

TEST(Opw, ForwardOfEveryInverseSolutionIsThePoseOnTenThousandPoses) {
  for (const Cell& cell : robots()) {
    ASSERT_EQ(cell.ik_solver->name(), "opw");
    Rng rng(17);
    int solutions = 0, original_found = 0;
    for (int t = 0; t < 10000; ++t) {
      const Eigen::VectorXd q = random_q(cell, rng);
      const Pose X = tool_pose(cell.robot, cell.group, q);
      for (const OpwSolution& s : opw_inverse(opw_of(cell), X)) {
        if (!s.valid) continue;
        ++solutions;
        const Eigen::VectorXd qs = Eigen::Map<const Eigen::VectorXd>(s.q.data(), 6);
        EXPECT_LT((tool_pose(cell.robot, cell.group, qs).matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-9) << cell.robot.name;
        double d = 0;
        for (int a = 0; a < 6; ++a) d = std::max(d, std::abs(std::remainder(qs[a] - q[a], 2 * M_PI)));
        original_found += d < 1e-6 ? 1 : 0;
      }
    }
    EXPECT_GE(original_found, 10000);  // the configuration the pose came from is always among them
    EXPECT_GT(solutions, 40000);
  }
}

// Every analytic in-limit solution is also found by the numeric ELMO, on a seeded sample,
// near the joint bounds and near singularities as well (until 2026-12-17 such poses were
// skipped: the numeric search missed some there; docs/six_axis.md).
TEST(Opw, NumericElmoFindsEveryAnalyticSolution) {
  for (const Cell& cell : robots()) {
    Rng rng(23);
    int solutions = 0;
    for (int t = 0; t < 40; ++t) {
      const Eigen::VectorXd q = random_q(cell, rng);
      const Pose X = tool_pose(cell.robot, cell.group, q);
      PoseTarget target;
      target.p_WT = X.translation();
      target.R_WT = X.linear();
      Rng r1(static_cast<std::uint64_t>(t)), r2(static_cast<std::uint64_t>(t));
      const IkResult analytic = cell.ik_solver->solve(cell.robot, cell.group, target, cell.planner.ik, {}, r1);
      const IkResult num = ik_all_solutions(cell.robot, cell.group, target, cell.planner.ik, {}, r2);  // the numeric search
      for (const Configuration& c : analytic.configurations) {
        ++solutions;
        bool found = false;
        for (const Configuration& d : num.configurations) found |= (c.q - d.q).cwiseAbs().maxCoeff() < 1e-6;
        EXPECT_TRUE(found) << cell.robot.name << " pose " << t << ": " << c.q.transpose();
      }
    }
    EXPECT_GT(solutions, 200);
  }
}

// Poses the random ones of six_axis_study came close to: a shoulder almost over axis 1,
// an elbow almost stretched, a wrist almost at q5 = 0, an arm bent back near q2's lower
// limit. There σ_min/σ_max is 1e-5 to 5e-2, the solutions sit in long valleys of F or in
// pairs at a fold with narrow basins, and the numeric search missed branches before
// the valley walk and the fold exploration (q rounded from those poses, so each is near
// its singularity, not on it).
TEST(Opw, NumericElmoFindsEveryBranchNearSingularities) {
  const Cell cell = robots().front();  // the KR 6
  const double poses[][6] = {
      {-0.1207, -3.1143, 2.5610, -1.2493, -0.0064, -2.5762},    // wrist
      {-2.0462, -2.3876, 1.5014, -2.9426, 1.9133, -4.8491},     // shoulder
      {1.2283, -2.7072, 2.0328, 0.7967, 0.0884, -1.6227},       // shoulder and wrist
      {-1.3686, 0.1265, 2.7085, -2.4571, 0.6708, -1.0994},      // shoulder, a valley of F
      {-1.8641, -0.4342, 0.0957, -3.1246, 0.7092, -5.5695},     // elbow fold
      {-0.68365, 0.10170, 0.01164, -0.65395, 2.02236, -5.66367},  // elbow
      {-2.65837, -3.17935, 0.50356, -0.70440, 0.67732, -0.15187},  // bent back near q2's limit
  };
  int solutions = 0;
  for (const auto& p : poses) {
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(p, 6);
    const Pose X = tool_pose(cell.robot, cell.group, q);
    PoseTarget target;
    target.p_WT = X.translation();
    target.R_WT = X.linear();
    Rng r1(1), r2(1);
    const IkResult analytic = cell.ik_solver->solve(cell.robot, cell.group, target, cell.planner.ik, {}, r1);
    const IkResult num = ik_all_solutions(cell.robot, cell.group, target, cell.planner.ik, {}, r2);
    for (const Configuration& c : analytic.configurations) {
      ++solutions;
      bool found = false;
      for (const Configuration& d : num.configurations) found |= (c.q - d.q).cwiseAbs().maxCoeff() < 1e-6;
      EXPECT_TRUE(found) << "pose q = " << q.transpose() << ": " << c.q.transpose() << " (sigma ratio "
                         << c.sigma_ratio << ")";
    }
    for (const Configuration& d : num.configurations) EXPECT_LT(goal_function(cell.robot, cell.group, target, d.q), 1e-18);
  }
  EXPECT_GT(solutions, 40);
}

TEST(Opw, WristSingularPosesAreFlaggedAndStillExact) {
  for (const Cell& cell : robots()) {
    Rng rng(31);
    for (int t = 0; t < 50; ++t) {
      Eigen::VectorXd q = random_q(cell, rng);
      q[4] = 0.0;  // θ5 = 0: the axes of joints 4 and 6 line up
      const Pose X = tool_pose(cell.robot, cell.group, q);
      bool flagged = false;
      for (const OpwSolution& s : opw_inverse(opw_of(cell), X)) {
        if (!s.valid) continue;
        flagged |= s.wrist_singular;
        EXPECT_LT((tool_pose(cell.robot, cell.group, Eigen::Map<const Eigen::VectorXd>(s.q.data(), 6)).matrix() - X.matrix())
                      .cwiseAbs().maxCoeff(), 1e-9);
      }
      EXPECT_TRUE(flagged);
    }
  }
}

TEST(Opw, WrongParametersForAUrdfAreRejected) {
  std::string wrong = kKukaOpw;
  wrong.replace(wrong.find("c2: 0.315"), 9, "c2: 0.300");
  try {
    load_text("wrong.yaml", robot_cell("kuka_kr6_r700_sixx.urdf", wrong));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robot.ik");
    EXPECT_NE(std::string(e.what()).find("do not match the URDF"), std::string::npos) << e.what();
  }
  try {  // the KUKA's parameters on the ABB
    load_text("swapped.yaml", robot_cell("abb_irb2400.urdf", kKukaOpw));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("do not match the URDF"), std::string::npos) << e.what();
  }
}

// The makers print π rounded (Motoman's GP7: `rpy="3.1415926 -1.570796 0"`): no
// parameters reproduce such a URDF exactly. The KR 6 with its flange's π/2 printed as
// 1.570796 (off by 3.3e-7, as the GP7's): the data-sheet parameters and the derived ones
// are accepted with a warning saying how close, every solution is exact on the URDF's own
// kinematics, and a wrong parameter is still refused.
TEST(Opw, AUrdfWithRoundedPiIsSolvedExactlyOnItsOwnKinematics) {
  std::string urdf = testing::read_file(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  const std::string exact = "rpy=\"0 1.5707963267948966 0\"";
  ASSERT_NE(urdf.find(exact), std::string::npos);
  urdf.replace(urdf.find(exact), exact.size(), "rpy=\"0 1.570796 0\"");
  for (std::size_t at; (at = urdf.find("../../meshes/")) != std::string::npos;) urdf.replace(at, 13, "");
  const std::string dir = testing::make_temp_dir();
  std::filesystem::copy(testing::source_path("meshes/kuka_kr6_r700_sixx"), dir + "/kuka_kr6_r700_sixx");
  std::ofstream(dir + "/rounded.urdf") << urdf;
  std::string wrong = kKukaOpw;
  wrong.replace(wrong.find("c2: 0.315"), 9, "c2: 0.314");
  EXPECT_THROW((void)load_text("rounded_wrong.yaml", robot_cell_at(dir + "/rounded.urdf", wrong)), InputError);
  for (const char* ik : {kKukaOpw, "{solver: opw}"}) {
    const Cell cell = load_text("rounded.yaml", robot_cell_at(dir + "/rounded.urdf", ik));
    ASSERT_EQ(cell.ik_solver->name(), "opw") << ik;
    bool warned = false;
    for (const std::string& w : cell.robot.warnings) warned |= w.find("not exactly (the URDF's numbers are rounded)") != std::string::npos;
    EXPECT_TRUE(warned) << ik;
    Rng rng(17), unused(1);
    int solved = 0;
    for (int t = 0; t < 200; ++t) {
      const Eigen::VectorXd q = random_q(cell, rng);
      const Pose X = tool_pose(cell.robot, cell.group, q);
      PoseTarget target;
      target.p_WT = X.translation();
      target.R_WT = X.linear();
      const IkResult r = cell.ik_solver->solve(cell.robot, cell.group, target, cell.planner.ik, {}, unused);
      bool found_q = false;
      for (const Configuration& c : r.configurations) {
        EXPECT_LT((tool_pose(cell.robot, cell.group, c.q).matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-9) << ik;
        found_q |= (c.q - q).cwiseAbs().maxCoeff() < 1e-6;
      }
      EXPECT_TRUE(found_q) << ik << ": the sampled configuration is among the solutions, " << t;
      solved += found_q;
    }
    EXPECT_EQ(solved, 200);
  }
}

// `ik: {solver: opw}` without numbers: the parameters are read off the URDF. They must
// reproduce the forward kinematics, and on the KR 6 and the IRB 2400 come out as the
// data-sheet values entered by hand above; `cellplan check` shows them.
TEST(Opw, ParametersAreDerivedFromTheUrdf) {
  const std::vector<Cell> given = robots();
  const char* urdfs[] = {"kuka_kr6_r700_sixx.urdf", "abb_irb2400.urdf"};
  for (int r = 0; r < 2; ++r) {
    const Cell cell = load_text("derived" + std::to_string(r) + ".yaml", robot_cell(urdfs[r], "{solver: opw}"));
    ASSERT_EQ(cell.ik_solver->name(), "opw") << urdfs[r];
    const OpwParameters& d = opw_of(cell);
    Rng rng(5);
    for (int t = 0; t < 500; ++t) {
      const Eigen::VectorXd q = random_q(cell, rng);
      EXPECT_LT((opw_forward(d, q.data()).matrix() - tool_pose(cell.robot, cell.group, q).matrix()).cwiseAbs().maxCoeff(), 1e-9);
    }
    // The search prefers positive signs and zero offsets, and so lands on the published
    // parameterisation of both arms.
    const OpwParameters& h = opw_of(given[static_cast<std::size_t>(r)]);
    const double dl[] = {d.a1, d.a2, d.b, d.c1, d.c2, d.c3, d.c4}, hl[] = {h.a1, h.a2, h.b, h.c1, h.c2, h.c3, h.c4};
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(dl[i], hl[i], 1e-9) << urdfs[r] << " length " << i;
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_NEAR(d.offsets[i], h.offsets[i], 1e-12) << urdfs[r] << " offset " << i;
      EXPECT_EQ(d.signs[i], h.signs[i]) << urdfs[r] << " sign " << i;
    }
    EXPECT_NE(check_table(cell, Plan{}, CheckVerdict{}).find("analytic OPW, a1 " + std::string(r == 0 ? "0.0250" : "0.1000")),
              std::string::npos);
  }
}

TEST(Opw, ChainsThatAreNotOrthoParallelAreRefused) {
  try {  // the paper's arm: four joints
    load_text("paper_opw.yaml", "cellplan: 1\nrobot:\n  urdf: " + testing::source_path("cells/robots/paper_arm.urdf") +
                                    "\n  tool_link: tip\n  ik: {solver: opw}\ntask:\n  coordinates: cylindrical\n  orientation: hand_angle\n"
                                    "  points:\n    - {r: 0.40, zeta: 0.15, theta: 1.0, chi: 0}\n");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robot.ik");
    EXPECT_NE(std::string(e.what()).find("six-axis"), std::string::npos) << e.what();
  }
  // The KR 6 with its wrist no longer spherical (joint 5 moved 1 cm off the forearm axis).
  std::string urdf = testing::read_file(testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf"));
  const std::size_t j5 = urdf.find("<joint name=\"joint_a5\"");
  ASSERT_NE(j5, std::string::npos);
  const std::size_t xyz = urdf.find("xyz=\"", j5);
  ASSERT_NE(xyz, std::string::npos);
  const std::size_t end = urdf.find('"', xyz + 5);
  std::istringstream v(urdf.substr(xyz + 5, end - xyz - 5));
  double x, y, z;
  v >> x >> y >> z;
  urdf.replace(xyz + 5, end - xyz - 5, std::to_string(x) + " " + std::to_string(y + 0.01) + " " + std::to_string(z));
  for (std::size_t at; (at = urdf.find("../../meshes/")) != std::string::npos;) {
    urdf.replace(at, 13, testing::meshes_from_temp_dir());
  }
  const std::string dir = testing::make_temp_dir();
  std::ofstream(dir + "/bent.urdf") << urdf;
  try {
    load_text("bent.yaml", robot_cell_at(dir + "/bent.urdf", "{solver: opw}"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robot.ik");
    EXPECT_NE(std::string(e.what()).find("cannot derive OPW parameters"), std::string::npos) << e.what();
  }
}

// The paper's arm cannot turn its hand about the hand axis: a target rotated 30° about
// it has no configuration; with that rotation left free, MINPATH finds a plan.
TEST(FreeAxis, SamplingTheToolRotationYieldsAPlanWhereAFixedOneHasNone) {
  Cell cell = testing::paper_cell();
  const Eigen::Matrix3d twist = Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (SupportPoint& p : cell.support_points) p.target.R_WT = *p.target.R_WT * twist;
  cell.start.reset();
  const Plan fixed = plan_cell(cell);
  EXPECT_EQ(fixed.status, PlanStatus::kUnreachable);
  for (int a = -180; a < 180; a += 10) cell.free_axis_angles.push_back(a * M_PI / 180);
  const Plan free = plan_cell(cell);
  ASSERT_EQ(free.status, PlanStatus::kSuccess);
  EXPECT_EQ(free.points.size(), 11u);
  EXPECT_EQ(free.points[0].ik.configurations.size(), 2u);  // the −30° sample reaches it
}

TEST(MachineTending, Kr6CellIsPlannedEndToEndAndCollisionFree) {
  const Cell cell = load_cell(testing::source_path("cells/kr6_pick_place.yaml"));
  ASSERT_EQ(cell.ik_solver->name(), "opw");
  ASSERT_TRUE(cell.pick_and_place);
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const Plan plan = plan_task(cell, &checker);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.back());
  ASSERT_EQ(plan.stretches.size(), 3u);
  EXPECT_TRUE(plan.stretches[1].proposed);  // around the guard
  EXPECT_TRUE(plan.dynamics.exceedances.empty());
  const Trajectory& tr = plan.timing->trajectory;
  Eigen::VectorXd q, qd, qdd;
  for (int i = 0; i <= 2000; ++i) {
    tr.evaluate(tr.duration() * i / 2000, q, qd, qdd);
    EXPECT_FALSE(checker.check_configuration(q).collision) << i;
    EXPECT_LE(qdd.cwiseAbs().cwiseQuotient(*cell.planner.timing.acceleration_limits).maxCoeff(), 1 + 1e-9);
  }
  // 2π copies of A4/A6 share their original's node check: fewer checks than
  // configurations, and every shared report is what a check of the copy itself says.
  std::size_t configurations = 0;
  for (const SupportPointResult& p : plan.points) {
    configurations += p.ik.configurations.size();
    ASSERT_EQ(p.contacts.size(), p.ik.configurations.size());
    for (std::size_t i = 0; i < p.contacts.size(); ++i) {
      const ContactReport direct = checker.check_configuration(p.ik.configurations[i].q);
      EXPECT_EQ(p.contacts[i].collision, direct.collision);
      if (std::isinf(direct.distance)) {  // every pair beyond its bound
        EXPECT_TRUE(std::isinf(p.contacts[i].distance));
      } else {
        EXPECT_NEAR(p.contacts[i].distance, direct.distance, 1e-9);
      }
      EXPECT_EQ(p.contacts[i].body_a + p.contacts[i].body_b, direct.body_a + direct.body_b);
    }
  }
  EXPECT_LT(plan.collision.node_checks * 2, static_cast<long long>(configurations));
}

// ---- ROS-Industrial OPW parameter files -------------------------------------------------

TEST(OpwParameterFile, ReadsTheFilesAsTheSupportPackagesPublishThem) {
  // kuka_kr6_support's R900-2 file: comments, deg() offsets.
  const OpwParameters p = read_opw_parameters_file(testing::source_path("tests/data/robots/kuka_kr6_support/config/opw_parameters_kr6r900_2.yaml"));
  EXPECT_EQ(p.a1, 0.025);
  EXPECT_EQ(p.a2, -0.025);
  EXPECT_EQ(p.b, 0.0);
  EXPECT_EQ(p.c1, 0.400);
  EXPECT_EQ(p.c2, 0.455);
  EXPECT_EQ(p.c3, 0.420);
  EXPECT_EQ(p.c4, 0.090);
  EXPECT_DOUBLE_EQ(p.offsets[1], -M_PI / 2);
  EXPECT_EQ(p.offsets[0], 0.0);
  const std::array<double, 6> signs{-1, 1, 1, -1, 1, -1};
  EXPECT_EQ(p.signs, signs);
}

TEST(OpwParameterFile, ACellNamesOneAndItIsCheckedAgainstTheUrdf) {
  // The KR 6 R700 sixx cell with the support package's own file instead of the numbers.
  const std::string file = testing::source_path("tests/data/robots/kuka_kr6_support/config/opw_kinematics_kr6r700sixx.yaml");
  std::string text = testing::read_file(testing::source_path("cells/kr6_pick_place.yaml"));
  const std::size_t at = text.find("  ik: {solver: opw,");
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = text.find("]}\n", text.find("signs:", at)) + 3;
  text.replace(at, end - at, "  ik: {solver: opw, parameters: " + file + "}\n");
  const Cell from_file = load_cell_text(testing::source_path("cells/kr6_from_file.yaml"), text);
  const Cell given = load_cell(testing::source_path("cells/kr6_pick_place.yaml"));
  const auto* solver = dynamic_cast<const OpwIkSolver*>(from_file.ik_solver.get());
  ASSERT_NE(solver, nullptr);
  const OpwParameters& p = solver->parameters();
  const OpwParameters& q = dynamic_cast<const OpwIkSolver&>(*given.ik_solver).parameters();
  EXPECT_EQ(p.a1, q.a1);
  EXPECT_EQ(p.c2, q.c2);
  EXPECT_EQ(p.c4, q.c4);
  EXPECT_EQ(p.signs, q.signs);
  EXPECT_NEAR(p.offsets[1], q.offsets[1], 1e-11);  // the file's -1.57079632679 is -π/2 to 5e-12
  // It plans the cell as the numbers do.
  const Plan a = plan_with_checks(from_file), b = plan_with_checks(given);
  ASSERT_EQ(a.status, PlanStatus::kSuccess);
  ASSERT_TRUE(a.timing && b.timing);
  EXPECT_NEAR(a.timing->duration, b.timing->duration, 1e-6 * b.timing->duration);
  // A wrong file (another robot's) is refused when the cell loads, naming the check.
  std::string other = text;
  other.replace(other.find(file), file.size(),
                testing::source_path("tests/data/robots/kuka_kr6_support/config/opw_parameters_kr6r900_2.yaml"));
  try {
    (void)load_cell_text(testing::source_path("cells/kr6_other.yaml"), other);
    ADD_FAILURE() << "another robot's parameters were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robot.ik.parameters") << e.what();
    EXPECT_NE(std::string(e.what()).find("do not match the URDF"), std::string::npos) << e.what();
  }
  // The file or the numbers, not both.
  std::string both = text;
  both.replace(both.find("parameters: "), 12, "a1: 0.025, parameters: ");
  EXPECT_THROW((void)load_cell_text(testing::source_path("cells/kr6_both.yaml"), both), InputError);
}

TEST(OpwParameterFile, AFaultIsNamedAtItsFileLineAndKey) {
  const std::string dir = testing::make_temp_dir();
  const auto error_of = [&](const std::string& text) {
    const std::string path = dir + "/opw.yaml";
    std::ofstream(path) << text;
    try {
      (void)read_opw_parameters_file(path);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      return std::make_pair(e.line(), e.field() + ": " + e.message());
    }
    return std::make_pair(-1, std::string("no error"));
  };
  const std::string good = "opw_kinematics_geometric_parameters:\n  a1: 0.025\n  a2: -0.035\n  b: 0\n  c1: 0.4\n  c2: 0.315\n"
                           "  c3: 0.365\n  c4: 0.08\nopw_kinematics_joint_offsets: [0, deg(-90), 0, 0, 0, 0]\n"
                           "opw_kinematics_joint_sign_corrections: [-1, 1, 1, -1, 1, -1]\n";
  EXPECT_EQ(error_of(good).first, -1) << error_of(good).second;
  auto e = error_of(std::string(good).replace(good.find("c4: 0.08"), 8, "c4: abc"));
  EXPECT_EQ(e.first, 8);
  EXPECT_NE(e.second.find("opw_kinematics_geometric_parameters.c4: expected a finite number or deg(x)"), std::string::npos) << e.second;
  e = error_of(std::string(good).replace(good.find("deg(-90)"), 8, "dg(-90)"));
  EXPECT_EQ(e.first, 9);
  EXPECT_NE(e.second.find("opw_kinematics_joint_offsets[1]"), std::string::npos) << e.second;
  e = error_of(std::string(good).replace(good.find("deg(-90)"), 8, "-90"));
  EXPECT_NE(e.second.find("degrees? write deg(x)"), std::string::npos) << e.second;
  e = error_of(std::string(good).replace(good.find("[-1, 1, 1,"), 10, "[-1, 2, 1,"));
  EXPECT_NE(e.second.find("opw_kinematics_joint_sign_corrections[1]: must be 1 or -1"), std::string::npos) << e.second;
  e = error_of(good + "opw_kinematics_extra: 1\n");
  EXPECT_NE(e.second.find("unknown key"), std::string::npos) << e.second;
  e = error_of(std::string(good).replace(good.find("  c1: 0.4\n"), 10, ""));
  EXPECT_NE(e.second.find("opw_kinematics_geometric_parameters.c1: missing"), std::string::npos) << e.second;
}

}  // namespace
}  // namespace cellplan
