// Vendors' collision meshes at the speed of simple ones (issue 32). Each cell — a robot as
// its maker publishes it, thousands of triangles per link — is planned side by side in
// one run four ways:
//   hulls:  the default, the search on the convex covers, the verdict on the meshes;
//   mesh:   planner.collision.geometry mesh, every check on the meshes (the reference);
//   boxes:  the same cell with each link mesh replaced by its bounding box in the link's
//           geometry frame (what a box-like model of the robot costs; boxes of links two
//           joints apart may overlap, then it does not plan, and says why);
//   shipped: the shipped cell of the same robot on its box-like meshes (cells/), where
//           there is one.
// Per variant: wall time (median of the repetitions), CPU time of the stages that take
// it, cycle time, the exact-mesh minimum clearance, and whether the plan was verified on
// the meshes. Per cell: the hulls / boxes and hulls / shipped wall-time ratios (the
// issue's target: ≤ 3) and the hulls / mesh cycle-time ratio (target: within 5 %).
// Prints JSON. The covers come from the disk cache after the first repetition.
//   build/bench/real_meshes [repetitions (default 3)] [CELL ...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cellplan/cell_loader.h"
#include "cellplan/json.h"
#include "cellplan/pipeline.h"
#include "timed_plan.h"
#include "cellplan/triangle_mesh.h"

using namespace cellplan;

namespace {

/// The cell with every link's mesh replaced by the box around it (in its geometry frame).
Cell with_boxes(const Cell& loaded) {
  Cell cell = loaded;
  for (Link& link : cell.robot.links) {
    for (Geometry& g : link.collision) {
      if (g.shape != Geometry::Shape::kMesh) continue;
      const TriangleMesh m = geometry_mesh(g);
      Eigen::Vector3d lo = m.vertices.front(), hi = lo;
      for (const auto& v : m.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      Geometry box;
      box.shape = Geometry::Shape::kBox;
      box.box_size = hi - lo;
      box.X_LG = g.X_LG * Eigen::Translation3d(0.5 * (lo + hi));
      g = box;
    }
  }
  return cell;
}

Json run(const Cell& cell, int repetitions) {
  double median_s = 0;
  const Plan plan = bench::timed_plan(cell, repetitions, median_s);
  Json j;
  j["planned"] = plan.status == PlanStatus::kSuccess;
  j["status"] = to_string(plan.status);
  if (!plan.diagnosis.empty()) j["diagnosis"] = plan.diagnosis.front();
  j["wall_s_median"] = median_s;
  Json stages = Json::object();
  for (const StageTiming& t : plan.timings) stages[t.stage] = t.cpu_ms / 1000.0;
  j["stage_cpu_s"] = stages;
  j["cycle_time_s"] = plan.timing ? Json(plan.timing->duration) : Json(nullptr);
  j["min_clearance_m"] = std::isfinite(plan.collision.min_clearance.distance) ? Json(plan.collision.min_clearance.distance) : Json(nullptr);
  j["search_geometry"] = plan.collision.geometry;
  j["hulls"] = plan.collision.hulls;
  j["distance_queries"] = plan.collision.distance_queries;
  // Verified: the reported clearances are the meshes' (the delivered motion re-checked on
  // them) and every pair kept its clearance.
  bool kept = plan.status == PlanStatus::kSuccess;
  for (const ClosestApproach& a : plan.collision.closest_approaches) kept = kept && !a.contact.collision;
  j["clearance_kept_on_meshes"] = kept;
  return j;
}

double ratio(const Json& a, const Json& b, const char* key) {
  return a[key].is_number() && b[key].is_number() ? a[key].get<double>() / b[key].get<double>() : NAN;
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  // Each published cell with the shipped cell of the same robot on box-like meshes, where
  // there is one (the same pick and place task; the KR 6 shipped is the R700 sixx).
  std::vector<std::pair<std::string, std::string>> cells;
  for (int i = 2; i < argc; ++i) cells.emplace_back(argv[i], std::string());
  if (cells.empty()) {
    const std::string published = std::string(CELLPLAN_SOURCE_DIR) + "/tests/data/robots/cells/";
    const std::string shipped = std::string(CELLPLAN_SOURCE_DIR) + "/cells/";
    cells = {{published + "kr6r900_xacro_pick_place.yaml", shipped + "kr6_pick_place.yaml"},
             {published + "ur5e_xacro_pick_place.yaml", shipped + "ur5e_pick_place.yaml"},
             {published + "sia5d_xacro_pick_place.yaml", std::string()}};
  }
  Json out = Json::array();
  for (const auto& [path, box_like] : cells) {
    const Cell cell = load_cell(path);
    Cell mesh = cell;
    mesh.planner.collision.geometry = CollisionGeometry::kMesh;
    Json row;
    row["cell"] = cell.name;
    row["joints"] = cell.group.dof();
    row["hulls"] = run(cell, repetitions);
    row["mesh"] = run(mesh, repetitions);
    row["boxes"] = run(with_boxes(cell), repetitions);
    row["wall_ratio_hulls_to_boxes"] = ratio(row["hulls"], row["boxes"], "wall_s_median");
    row["wall_ratio_mesh_to_boxes"] = ratio(row["mesh"], row["boxes"], "wall_s_median");
    if (!box_like.empty()) {
      const Cell shipped = load_cell(box_like);
      row["shipped_cell"] = shipped.name;
      row["shipped"] = run(shipped, repetitions);
      row["wall_ratio_hulls_to_shipped"] = ratio(row["hulls"], row["shipped"], "wall_s_median");
      row["wall_ratio_mesh_to_shipped"] = ratio(row["mesh"], row["shipped"], "wall_s_median");
    }
    row["cycle_ratio_hulls_to_mesh"] = ratio(row["hulls"], row["mesh"], "cycle_time_s");
    out.push_back(row);
  }
  std::printf("%s\n", dump_json(out).c_str());
  return 0;
}
