// The scaling study: how each stage's cost grows with the number of support points M,
// configurations per point S, joints n and obstacles. Synthetic tasks are generated
// here, deterministically (seeded), so every figure is reproducible:
//   build/bench/scaling_study [repetitions]      (JSON on stdout; docs/benchmarks.md)
// Figures are medians over the repetitions, measured one after the other in one run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/configuration_graph.h"
#include "cellplan/json.h"
#include "cellplan/planner.h"
#include "cellplan/random.h"
#include "cellplan/time_scaling.h"

using namespace cellplan;

namespace {

int reps = 5;

double median_ms(const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

/// A smooth random joint path of M points in n joints (steps of about 0.01 rad).
std::vector<Eigen::VectorXd> smooth_path(int M, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::VectorXd> q;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), v = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < M; ++k) {
    for (int a = 0; a < n; ++a) {
      v[a] = 0.9 * v[a] + rng.uniform(-0.01, 0.01);
      x[a] += v[a];
    }
    q.push_back(x);
  }
  return q;
}

/// The paper's curve C resampled at M support points (the straight task-coordinate
/// interpolation between its 11 points, λ uniform).
Cell paper_resampled(const Cell& paper, int M) {
  Cell cell = paper;
  std::vector<TaskPoint> pts;
  const int segments = static_cast<int>(paper.support_points.size()) - 1;
  for (int i = 0; i < M; ++i) {
    const double u = static_cast<double>(i) * segments / (M - 1);
    const int k = std::min(segments - 1, static_cast<int>(u));
    pts.push_back(interpolate(paper.support_points[static_cast<std::size_t>(k)].point,
                              paper.support_points[static_cast<std::size_t>(k + 1)].point, u - k));
  }
  cell.support_points = make_support_points(cell.coordinates, cell.orientation, pts);
  return cell;
}

/// n random boxes around the arm's workspace.
std::vector<WorldObject> random_boxes(int count, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<WorldObject> out;
  for (int b = 0; b < count; ++b) {
    WorldObject o;
    o.name = "box" + std::to_string(b);
    o.geometry.shape = Geometry::Shape::kBox;
    o.geometry.box_size = Eigen::Vector3d(rng.uniform(0.02, 0.1), rng.uniform(0.02, 0.1), rng.uniform(0.02, 0.1));
    const double r = rng.uniform(0.3, 0.9), th = rng.uniform(0, 2 * M_PI);
    o.X_WO.translation() = Eigen::Vector3d(r * std::cos(th), r * std::sin(th), rng.uniform(0.0, 1.0));
    out.push_back(o);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) reps = std::max(1, std::atoi(argv[1]));
  Json out = Json::object();
  out["repetitions"] = reps;

  // 1. MINPATH: M points × S configurations × n joints (random configurations).
  Json minpath = Json::array();
  for (int n : {4, 6}) {
    for (int S : {2, 8}) {
      for (int M : {10, 100, 1000, 10000}) {
        Rng rng(static_cast<std::uint64_t>(M * 31 + S));
        std::vector<std::vector<Eigen::VectorXd>> layers(static_cast<std::size_t>(M));
        for (auto& l : layers) {
          for (int j = 0; j < S; ++j) l.push_back(Eigen::VectorXd::NullaryExpr(n, [&] { return rng.uniform(-3, 3); }));
        }
        const ConfigurationGraph g = make_configuration_graph(n, layers);
        const EdgeMetric m = make_edge_metric(Metric::kTime, Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(n));
        MinPathData data;
        const double t = median_ms([&] { min_path(g, m, std::nullopt, data); });
        Json row = Json::object();
        row["M"] = M;
        row["S"] = S;
        row["n"] = n;
        row["ms"] = t;
        row["ns_per_edge"] = 1e6 * t / (static_cast<double>(M - 1) * S * S);
        minpath.push_back(row);
      }
    }
  }
  out["minpath"] = minpath;

  // 2. SOTOS: M points × n joints of a smooth joint path, fixed α = 1.1.
  Json sotos = Json::array();
  for (int n : {4, 6}) {
    for (int M : {10, 100, 1000, 10000}) {
      const auto q = smooth_path(M, n, static_cast<std::uint64_t>(M + n));
      int iterations = 0;
      const double t = median_ms([&] { iterations = time_scale(q, Eigen::VectorXd::Ones(n), TimingOptions{}).details.stretch_iterations; });
      Json row = Json::object();
      row["M"] = M;
      row["n"] = n;
      row["ms"] = t;
      row["stretch_iterations"] = iterations;
      row["us_per_point_and_iteration"] = 1e3 * t / (static_cast<double>(M) * std::max(1, iterations + 1));
      sotos.push_back(row);
    }
  }
  out["sotos"] = sotos;

  // 3. ELMO and the whole plan on the paper's curve resampled at M points, without and
  //    with collision checking (the paper's tray and obstacle).
  const Cell paper = load_cell(CELLPLAN_SOURCE_DIR "/cells/paper_pick_place.yaml");
  Json plans = Json::array();
  for (int M : {11, 101, 1001}) {
    const Cell cell = paper_resampled(paper, M);
    for (bool collision : {false, true}) {
      std::optional<CollisionScene> scene;
      if (collision) scene.emplace(cell);
      Plan last;
      std::vector<std::vector<double>> stage(16);
      std::vector<std::string> names;
      for (int r = 0; r < reps; ++r) {
        std::optional<CollisionChecker> checker;
        if (scene) checker.emplace(*scene);
        last = plan_cell(cell, checker ? &*checker : nullptr);
        names.clear();
        for (std::size_t i = 0; i < last.timings.size() && i < stage.size(); ++i) {
          stage[i].push_back(last.timings[i].ms);
          names.push_back(last.timings[i].stage);
        }
      }
      Json row = Json::object();
      row["M"] = M;
      row["collision"] = collision;
      row["status"] = to_string(last.status);
      row["support_points"] = static_cast<int>(last.points.size());
      row["edge_checks"] = static_cast<long long>(last.collision.edge_checks);
      Json st = Json::object();
      for (std::size_t i = 0; i < names.size(); ++i) {
        auto v = stage[i];
        std::sort(v.begin(), v.end());
        st[names[i]] = v[v.size() / 2];
      }
      row["stages_ms"] = st;
      plans.push_back(row);
    }
  }
  out["paper_curve_plans"] = plans;

  // 4. Collision checks against 0 … 50 random boxes (plus the arm's self pairs).
  Json boxes = Json::array();
  const Cell& cell = paper;
  Rng rng(99);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 200; ++i) {
    Eigen::VectorXd q(4);
    for (int a = 0; a < 4; ++a) q[a] = rng.uniform(cell.group.limits.lower()[a], cell.group.limits.upper()[a]);
    qs.push_back(q);
  }
  for (int count : {0, 5, 10, 25, 50}) {
    const std::vector<WorldObject> objects = random_boxes(count, static_cast<std::uint64_t>(count) + 7);
    const CollisionScene scene(cell.robot, cell.group, objects, cell.planner.collision, {}, cell.planner.seed);
    CollisionChecker checker(scene);
    const double node = median_ms([&] {
      for (const auto& q : qs) checker.check_configuration(q);
    }) / static_cast<double>(qs.size());
    const double edge = median_ms([&] {
      for (std::size_t i = 0; i + 1 < 40; ++i) checker.check_motion(qs[i], qs[i] + 0.1 * (qs[i + 1] - qs[i]));
    }) / 39.0;
    Json row = Json::object();
    row["obstacles"] = count;
    row["checked_pairs"] = scene.num_checked_pairs();
    row["node_check_us"] = 1e3 * node;
    row["edge_check_us"] = 1e3 * edge;
    boxes.push_back(row);
  }
  out["collision_vs_obstacles"] = boxes;
  std::fputs(cellplan::dump_json(out).c_str(), stdout);
  return 0;
}
