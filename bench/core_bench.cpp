// Microbenchmarks of the core stages (Google Benchmark). Figures are medians of
// repetitions: run as
//   build/bench/cellplan_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "cellplan/cell_loader.h"
#include "cellplan/configuration_graph.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/ik_all_solutions.h"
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

void BM_ElmoMinpathPaperCell(benchmark::State& state) {
  const Cell& cell = paper_cell();
  for (auto _ : state) {
    const Plan plan = plan_cell(cell);
    benchmark::DoNotOptimize(plan.path.cost);
  }
}
BENCHMARK(BM_ElmoMinpathPaperCell)->Unit(benchmark::kMicrosecond);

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

}  // namespace

BENCHMARK_MAIN();
