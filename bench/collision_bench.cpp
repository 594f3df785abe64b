// Collision benchmarks (Google Benchmark): node and edge checks on the paper cell, the
// whole collision-aware plan, lazy against eager edge checking, and each of them with
// the convex shapes' distances by GJK (gjk:1, the default) against FCL's mesh BVH
// everywhere (gjk:0), side by side in one run; the plan without collision checks for
// the ratio.
//   build/bench/cellplan_collision_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "cellplan/elmo.h"
#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/planner.h"
#include "cellplan/random.h"

namespace {

using namespace cellplan;

const Cell& paper_cell() {
  static const Cell cell = load_cell(CELLPLAN_SOURCE_DIR "/cells/paper_pick_place.yaml");
  return cell;
}

/// The paper cell with GJK for its convex shapes on or off.
Cell paper_cell_gjk(bool gjk) {
  Cell cell = paper_cell();
  cell.planner.collision.convex_distance = gjk;
  return cell;
}

std::vector<Eigen::VectorXd> planned_configurations() {
  const Cell& cell = paper_cell();
  std::vector<Eigen::VectorXd> q;
  for (const auto& p : elmo(PlanningProblem(cell))) q.push_back(p.ik.configurations.front().q);
  return q;
}

// A mesh node check: the robot's four link meshes against the tray and the obstacle
// meshes plus three self pairs, at the planned configurations (the planner's case).
void BM_NodeCheckMesh(benchmark::State& state) {
  const Cell cell = paper_cell_gjk(state.range(0) != 0);
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const auto q = planned_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(checker.check_configuration(q[i++ % q.size()]).collision);
  }
  state.counters["checks_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_NodeCheckMesh)->Arg(1)->Arg(0)->ArgName("gjk")->Unit(benchmark::kMicrosecond);

// The same against primitives: the obstacle and tray replaced by boxes.
void BM_NodeCheckPrimitive(benchmark::State& state) {
  Cell cell = paper_cell_gjk(state.range(0) != 0);
  cell.objects[0].geometry.shape = Geometry::Shape::kBox;
  cell.objects[0].geometry.box_size = Eigen::Vector3d(0.16, 0.16, 0.04);
  cell.objects[1].geometry.shape = Geometry::Shape::kBox;
  cell.objects[1].geometry.box_size = Eigen::Vector3d(0.14, 0.12, 0.45);
  cell.objects[1].X_WO.translation().z() += 0.225;
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const auto q = planned_configurations();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(checker.check_configuration(q[i++ % q.size()]).collision);
}
BENCHMARK(BM_NodeCheckPrimitive)->Arg(1)->Arg(0)->ArgName("gjk")->Unit(benchmark::kMicrosecond);

// An edge check: each elementary motion of the planned sequence, continuous.
void BM_EdgeCheck(benchmark::State& state) {
  const Cell cell = paper_cell_gjk(state.range(0) != 0);
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const auto q = planned_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % (q.size() - 1);
    benchmark::DoNotOptimize(checker.check_motion(q[k], q[k + 1]).feasible);
  }
  state.counters["checks_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EdgeCheck)->Arg(1)->Arg(0)->ArgName("gjk")->Unit(benchmark::kMicrosecond);

void BM_SceneConstruction(benchmark::State& state) {
  const Cell& cell = paper_cell();
  for (auto _ : state) {
    const CollisionScene scene(cell);
    benchmark::DoNotOptimize(scene.num_checked_pairs());
  }
}
BENCHMARK(BM_SceneConstruction)->Unit(benchmark::kMillisecond);

// The whole collision-aware plan of the paper cell (the scene built once per cell).
void BM_FullPlanWithCollision(benchmark::State& state) {
  Cell cell = paper_cell_gjk(state.range(1) != 0);
  cell.planner.lazy_edges = state.range(0) != 0;
  const CollisionScene scene(cell);
  long long edges = 0;
  for (auto _ : state) {
    CollisionChecker checker(scene);
    const Plan plan = plan_cell(cell, &checker);
    edges = plan.collision.edge_checks;
    benchmark::DoNotOptimize(plan.path.cost);
  }
  state.counters["edge_checks"] = static_cast<double>(edges);
}
BENCHMARK(BM_FullPlanWithCollision)
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Args({0, 0})
    ->ArgNames({"lazy", "gjk"})
    ->Unit(benchmark::kMillisecond);

// The same plan without collision checks: the collision-aware plan's reference.
void BM_FullPlanWithoutCollision(benchmark::State& state) {
  const Cell& cell = paper_cell();
  for (auto _ : state) {
    const Plan plan = plan_cell(cell, nullptr);
    benchmark::DoNotOptimize(plan.path.cost);
  }
}
BENCHMARK(BM_FullPlanWithoutCollision)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
