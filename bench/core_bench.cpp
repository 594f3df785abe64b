// Microbenchmarks of the core stages (Google Benchmark). Figures are medians of
// repetitions: run as
//   build/bench/cellplan_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "cellplan/elmo.h"
#include "cellplan/cell_loader.h"
#include "cellplan/configuration_graph.h"
#include "cellplan/dynamics.h"
#include "cellplan/time_scaling.h"
#include "cellplan/urdf_loader.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/generated_kinematics.h"
#include "cellplan/ik_all_solutions.h"
#include "cellplan/opw_kinematics.h"
#include "cellplan/planner.h"
#include "cellplan/random.h"

namespace {

using namespace cellplan;

const Cell& paper_cell() {
  static const Cell cell = load_cell(CELLPLAN_SOURCE_DIR "/cells/paper_pick_place.yaml");
  return cell;
}

void BM_ForwardKinematicsAllLinks(benchmark::State& state) {
  const Cell& cell = paper_cell();
  KinematicsData data(cell.robot);
  Eigen::VectorXd q(4);
  q << 1.0, -0.8, 3.8, 1.7;
  for (auto _ : state) {
    forward_kinematics(cell.robot, q, data);
    benchmark::DoNotOptimize(data.X_WL.back());
  }
}
BENCHMARK(BM_ForwardKinematicsAllLinks);

void BM_ToolJacobian(benchmark::State& state) {
  const Cell& cell = paper_cell();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 4);
  Pose X;
  Eigen::VectorXd q(4);
  q << 1.0, -0.8, 3.8, 1.7;
  for (auto _ : state) {
    tool_pose_and_jacobian(cell.robot, cell.group, q, X, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_ToolJacobian);

// The same through the generated closed-form code (planner.kinematics: generated).
void BM_ToolJacobianGenerated(benchmark::State& state) {
  const Cell& cell = paper_cell();
  PlanningGroup group = cell.group;
  group.generated = find_generated_kinematics("paper_arm", "tip");
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 4);
  Pose X;
  Eigen::VectorXd q(4);
  q << 1.0, -0.8, 3.8, 1.7;
  for (auto _ : state) {
    tool_pose_and_jacobian(cell.robot, group, q, X, J);
    benchmark::DoNotOptimize(J.data());
  }
}
BENCHMARK(BM_ToolJacobianGenerated);

void BM_MassMatrixGeneric(benchmark::State& state) {
  const Cell& cell = paper_cell();
  Eigen::VectorXd q(4);
  q << 1.0, -0.8, 3.8, 1.7;
  for (auto _ : state) benchmark::DoNotOptimize(mass_matrix(cell.robot, q)(0, 0));
}
BENCHMARK(BM_MassMatrixGeneric);

void BM_MassMatrixGenerated(benchmark::State& state) {
  const GeneratedKinematics* g = find_generated_kinematics("paper_arm", "tip");
  const double q[4] = {1.0, -0.8, 3.8, 1.7};
  double M[16];
  for (auto _ : state) {
    g->mass_matrix(q, M);
    benchmark::DoNotOptimize(M[0]);
  }
}
BENCHMARK(BM_MassMatrixGenerated);

void BM_ChristoffelGeneric(benchmark::State& state) {
  const Cell& cell = paper_cell();
  Eigen::VectorXd q(4);
  q << 1.0, -0.8, 3.8, 1.7;
  for (auto _ : state) benchmark::DoNotOptimize(lagrange_terms(cell.robot, q, standard_gravity()).christoffel[0](0, 0));
}
BENCHMARK(BM_ChristoffelGeneric)->Unit(benchmark::kMicrosecond);

void BM_ChristoffelGenerated(benchmark::State& state) {
  const GeneratedKinematics* g = find_generated_kinematics("paper_arm", "tip");
  const double q[4] = {1.0, -0.8, 3.8, 1.7};
  double G[64];
  for (auto _ : state) {
    g->christoffel(q, G);
    benchmark::DoNotOptimize(G[0]);
  }
}
BENCHMARK(BM_ChristoffelGenerated)->Unit(benchmark::kMicrosecond);

// All configurations of one support point (P6), without and with continuation
// seeds from the previous point's configurations.
void BM_ElmoOnePoint(benchmark::State& state) {
  const Cell& cell = paper_cell();
  const bool continued = state.range(0) != 0;
  std::vector<Eigen::VectorXd> seeds;
  if (continued) {
    Rng rng(1);
    for (const auto& c : ik_all_solutions(cell.robot, cell.group, cell.support_points[4].target,
                                          cell.planner.ik, {}, rng).configurations) {
      seeds.push_back(c.q);
    }
  }
  std::size_t found = 0;
  for (auto _ : state) {
    Rng rng(2);
    const IkResult r = ik_all_solutions(cell.robot, cell.group, cell.support_points[5].target,
                                        cell.planner.ik, seeds, rng);
    found = r.configurations.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["configurations"] = static_cast<double>(found);
}
BENCHMARK(BM_ElmoOnePoint)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// ELMO at all 11 points (with continuation), Γ_L and MINPATH.
void BM_ElmoMinpathPaperCell(benchmark::State& state) {
  const Cell& cell = paper_cell();
  const EdgeMetric metric = make_edge_metric(cell.planner.metric, cell.planner.velocity_limits,
                                             cell.planner.energy_coefficients);
  for (auto _ : state) {
    const auto points = elmo(PlanningProblem(cell));
    std::vector<std::vector<Eigen::VectorXd>> layers;
    for (const auto& p : points) {
      std::vector<Eigen::VectorXd> layer;
      for (const auto& c : p.ik.configurations) layer.push_back(c.q);
      layers.push_back(std::move(layer));
    }
    const ConfigurationGraph g = make_configuration_graph(cell.group.dof(), layers);
    const MinPathResult r = min_path(g, metric, 0);
    benchmark::DoNotOptimize(r.cost);
  }
}
BENCHMARK(BM_ElmoMinpathPaperCell)->Unit(benchmark::kMicrosecond);

// The whole plan: ELMO, MINPATH, SOTOS on 16 k-best + pure candidates, dynamics.
void BM_FullPlanPaperCell(benchmark::State& state) {
  const Cell& cell = paper_cell();
  for (auto _ : state) {
    const Plan plan = plan_cell(cell);
    benchmark::DoNotOptimize(plan.path.cost);
  }
}
BENCHMARK(BM_FullPlanPaperCell)->Unit(benchmark::kMicrosecond);

// MINPATH alone: M support points × S configurations × n joints.
void BM_Minpath(benchmark::State& state) {
  const int M = static_cast<int>(state.range(0)), S = static_cast<int>(state.range(1)),
            n = static_cast<int>(state.range(2));
  Rng rng(5);
  std::vector<std::vector<Eigen::VectorXd>> layers(static_cast<std::size_t>(M));
  for (auto& layer : layers) {
    for (int j = 0; j < S; ++j) {
      Eigen::VectorXd q(n);
      for (int a = 0; a < n; ++a) q[a] = rng.uniform(-3, 3);
      layer.push_back(q);
    }
  }
  const ConfigurationGraph g = make_configuration_graph(n, layers);
  const EdgeMetric metric = make_edge_metric(Metric::kTime, Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n));
  MinPathData data;
  for (auto _ : state) {
    const MinPathResult r = min_path(g, metric, std::nullopt, data);
    benchmark::DoNotOptimize(r.cost);
  }
}
BENCHMARK(BM_Minpath)->Args({1000, 8, 6})->Unit(benchmark::kMicrosecond);

// SOTOS on the paper's cell: configuration 1 throughout (the planned sequence).
void BM_SotosPaperCell(benchmark::State& state) {
  const Cell& cell = paper_cell();
  std::vector<Eigen::VectorXd> q;
  for (const auto& p : elmo(PlanningProblem(cell))) q.push_back(p.ik.configurations.front().q);
  int iterations = 0;
  for (auto _ : state) {
    const TimeScalingResult r = time_scale(q, cell.planner.velocity_limits, cell.planner.timing);
    iterations = r.details.stretch_iterations;
    benchmark::DoNotOptimize(r.trajectory.duration());
  }
  state.counters["stretch_iterations"] = iterations;
}
BENCHMARK(BM_SotosPaperCell)->Unit(benchmark::kMicrosecond);

// SOTOS on M support points × 6 joints of a smooth random joint path.
void BM_SotosLong(benchmark::State& state) {
  const int M = static_cast<int>(state.range(0));
  Rng rng(9);
  std::vector<Eigen::VectorXd> q;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6), v = Eigen::VectorXd::Zero(6);
  for (int k = 0; k < M; ++k) {
    for (int a = 0; a < 6; ++a) {
      v[a] = 0.9 * v[a] + rng.uniform(-0.01, 0.01);
      x[a] += v[a];
    }
    q.push_back(x);
  }
  TimingOptions opt;
  opt.rule = state.range(1) ? TimingOptions::StretchRule::kExceedance : TimingOptions::StretchRule::kFixed;
  int iterations = 0;
  for (auto _ : state) {
    const TimeScalingResult r = time_scale(q, Eigen::VectorXd::Ones(6), opt);
    iterations = r.details.stretch_iterations;
    benchmark::DoNotOptimize(r.trajectory.duration());
  }
  state.counters["stretch_iterations"] = iterations;
}
BENCHMARK(BM_SotosLong)->Args({1000, 0})->Args({1000, 1})->Unit(benchmark::kMicrosecond);

// Drive torques (RNEA) along a 10 000-sample trajectory of a 6-joint arm.
const char* kSixJointArm = R"(<?xml version="1.0"?>
<robot name="six">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.4"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="2" effort="100"/></joint>
  <link name="l1"><inertial><origin xyz="0 0 0.1"/><mass value="5"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.02"/></inertial></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.03 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" velocity="2" effort="100"/></joint>
  <link name="l2"><inertial><origin xyz="0 0 0.15"/><mass value="4"/><inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.32"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" velocity="2" effort="60"/></joint>
  <link name="l3"><inertial><origin xyz="0.1 0 0"/><mass value="3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" velocity="3" effort="20"/></joint>
  <link name="l4"><inertial><origin xyz="0.02 0 0"/><mass value="1"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0.05 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" velocity="3" effort="20"/></joint>
  <link name="l5"><inertial><origin xyz="0.02 0 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/><origin xyz="0.08 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" velocity="3" effort="10"/></joint>
  <link name="l6"><inertial><origin xyz="0.02 0 0"/><mass value="0.3"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/></inertial></link>
</robot>)";

void BM_TorquesAlongTrajectory(benchmark::State& state) {
  const RobotModel model = parse_urdf(kSixJointArm, "/tmp/six.urdf");
  const int samples = static_cast<int>(state.range(0));
  std::vector<Eigen::VectorXd> q(static_cast<std::size_t>(samples)), qd = q, qdd = q;
  Rng rng(3);
  for (int i = 0; i < samples; ++i) {
    q[static_cast<std::size_t>(i)] = Eigen::VectorXd::NullaryExpr(6, [&] { return rng.uniform(-2, 2); });
    qd[static_cast<std::size_t>(i)] = Eigen::VectorXd::NullaryExpr(6, [&] { return rng.uniform(-2, 2); });
    qdd[static_cast<std::size_t>(i)] = Eigen::VectorXd::NullaryExpr(6, [&] { return rng.uniform(-5, 5); });
  }
  RneaData data(model);
  for (auto _ : state) {
    double acc = 0;
    for (int i = 0; i < samples; ++i) {
      const auto k = static_cast<std::size_t>(i);
      acc += inverse_dynamics_rnea(model, q[k], qd[k], qdd[k], standard_gravity(), data)[1];
    }
    benchmark::DoNotOptimize(acc);
  }
}
BENCHMARK(BM_TorquesAlongTrajectory)->Arg(10000)->Unit(benchmark::kMillisecond);

// The Lagrange form at one state (metric, exact Christoffel symbols, gravity).
void BM_LagrangeTerms(benchmark::State& state) {
  const RobotModel model = parse_urdf(kSixJointArm, "/tmp/six.urdf");
  Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.3);
  for (auto _ : state) {
    const LagrangeTerms L = lagrange_terms(model, q, standard_gravity());
    benchmark::DoNotOptimize(L.metric(0, 0));
  }
}
BENCHMARK(BM_LagrangeTerms)->Unit(benchmark::kMicrosecond);

// The analytic OPW solver, all 8 branches of one pose of the KUKA KR 6 R700 sixx.
void BM_OpwInverse(benchmark::State& state) {
  OpwParameters p;
  p.a1 = 0.025; p.a2 = -0.035; p.c1 = 0.400; p.c2 = 0.315; p.c3 = 0.365; p.c4 = 0.080;
  p.offsets = {0, -M_PI / 2, 0, 0, 0, 0};
  p.signs = {-1, 1, 1, -1, 1, -1};
  const double q[6] = {0.3, -1.2, 1.4, 0.5, 0.8, -0.4};
  const Pose X = opw_forward(p, q);
  for (auto _ : state) {
    const auto sols = opw_inverse(p, X);
    benchmark::DoNotOptimize(sols[7].q[5]);
  }
}
BENCHMARK(BM_OpwInverse);

// Sub-microsecond calls timed in batches over many different inputs (one pose, timed
// alone, lets the branch predictor learn it and reads mostly the clock): each iteration
// is a batch of 1024 calls on 1024 seeded random inputs; the figure to read is the
// counter "per_call" (CPU time per call), beside the per-batch time.
constexpr int kBatch = 1024;

void per_call(benchmark::State& state) {
  state.counters["per_call"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kBatch, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_OpwInverseBatch(benchmark::State& state) {
  OpwParameters p;
  p.a1 = 0.025; p.a2 = -0.035; p.c1 = 0.400; p.c2 = 0.315; p.c3 = 0.365; p.c4 = 0.080;
  p.offsets = {0, -M_PI / 2, 0, 0, 0, 0};
  p.signs = {-1, 1, 1, -1, 1, -1};
  Rng rng(11);
  std::vector<Pose> poses;
  for (int i = 0; i < kBatch; ++i) {
    double q[6];
    for (double& x : q) x = rng.uniform(-2.5, 2.5);
    poses.push_back(opw_forward(p, q));
  }
  for (auto _ : state) {
    for (const Pose& X : poses) {
      const auto sols = opw_inverse(p, X);
      benchmark::DoNotOptimize(sols[7].q[5]);
    }
  }
  per_call(state);
}
BENCHMARK(BM_OpwInverseBatch)->Unit(benchmark::kMicrosecond);

void BM_ForwardKinematicsBatch(benchmark::State& state) {
  const Cell& cell = paper_cell();
  KinematicsData data(cell.robot);
  Rng rng(12);
  std::vector<Eigen::VectorXd> qs(kBatch, Eigen::VectorXd(4));
  for (Eigen::VectorXd& q : qs) {
    for (int a = 0; a < 4; ++a) q[a] = rng.uniform(-2.0, 2.0);
  }
  for (auto _ : state) {
    for (const Eigen::VectorXd& q : qs) {
      forward_kinematics(cell.robot, q, data);
      benchmark::DoNotOptimize(data.X_WL.back());
    }
  }
  per_call(state);
}
BENCHMARK(BM_ForwardKinematicsBatch)->Unit(benchmark::kMicrosecond);

void BM_RneaKr6Batch(benchmark::State& state) {
  const RobotModel model = load_urdf(CELLPLAN_SOURCE_DIR "/cells/robots/kuka_kr6_r700_sixx.urdf");
  RneaData data(model);
  Rng rng(13);
  std::vector<Eigen::VectorXd> q(kBatch, Eigen::VectorXd(6)), qd = q, qdd = q;
  for (int i = 0; i < kBatch; ++i) {
    for (int a = 0; a < 6; ++a) {
      q[static_cast<std::size_t>(i)][a] = rng.uniform(-2.0, 2.0);
      qd[static_cast<std::size_t>(i)][a] = rng.uniform(-3.0, 3.0);
      qdd[static_cast<std::size_t>(i)][a] = rng.uniform(-10.0, 10.0);
    }
  }
  for (auto _ : state) {
    for (int i = 0; i < kBatch; ++i) {
      const auto k = static_cast<std::size_t>(i);
      benchmark::DoNotOptimize(inverse_dynamics_rnea(model, q[k], qd[k], qdd[k], standard_gravity(), data).data());
    }
  }
  per_call(state);
}
BENCHMARK(BM_RneaKr6Batch)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
