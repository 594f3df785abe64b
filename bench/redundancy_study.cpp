// Seven-joint arms: how densely ELMO samples the self-motion (planner.ik.redundancy) and
// what it costs. Each cell is planned with its samples (default 32) and with twice as
// many, side by side in one run: wall time (median of the repetitions), configurations
// per support point (max, mean), edges of the last graph Γ_L, MINPATH's Σ τ and the cycle
// time, and the
// ratio of the two cycle times (the sample is dense enough when doubling it changes the
// cycle by little). Prints JSON.
//   build/bench/redundancy_study [repetitions (default 3)] [CELL ...]
// Without cells: tests/data/robots/cells/iiwa14_xacro_pick_place.yaml and
// sia5d_xacro_pick_place.yaml (the iiwa 14 and the SIA5D as their support packages
// publish them).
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

using namespace cellplan;

namespace {

Json run(const Cell& loaded, int samples, int repetitions) {
  Cell cell = loaded;
  cell.planner.ik.redundancy_samples = samples;
  double median_s = 0;
  const Plan plan = bench::timed_plan(cell, repetitions, median_s);
  std::size_t most = 0, all = 0;
  for (const SupportPointResult& p : plan.points) {
    most = std::max(most, p.ik.configurations.size());
    all += p.ik.configurations.size();
  }
  Json j;
  j["samples"] = samples;
  j["planned"] = plan.status == PlanStatus::kSuccess;
  j["wall_s_median"] = median_s;
  j["support_points"] = plan.points.size();
  j["configurations_per_point_max"] = most;
  j["configurations_per_point_mean"] = plan.points.empty() ? 0.0 : static_cast<double>(all) / static_cast<double>(plan.points.size());
  std::size_t edges = 0;  // Γ_L joins every configuration of a point to every one of the next
  for (int k = 0; k + 1 < plan.graph.num_layers(); ++k) {
    edges += static_cast<std::size_t>(plan.graph.layer_size(k)) * static_cast<std::size_t>(plan.graph.layer_size(k + 1));
  }
  j["graph_edges"] = edges;
  j["minpath_cost"] = plan.minpath.found ? Json(plan.minpath.cost) : Json(nullptr);  // the paper's Σ τ
  j["cycle_time_s"] = plan.timing ? Json(plan.timing->duration) : Json(nullptr);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  std::vector<std::string> cells;
  for (int i = 2; i < argc; ++i) cells.emplace_back(argv[i]);
  if (cells.empty()) {
    for (const char* c : {"iiwa14_xacro_pick_place.yaml", "sia5d_xacro_pick_place.yaml"}) {
      cells.push_back(std::string(CELLPLAN_SOURCE_DIR) + "/tests/data/robots/cells/" + c);
    }
  }
  Json out = Json::array();
  for (const std::string& path : cells) {
    const Cell cell = load_cell(path);
    const int n = cell.planner.ik.redundancy_samples > 0 ? cell.planner.ik.redundancy_samples : kDefaultRedundancySamples;
    Json row;
    row["cell"] = cell.name;
    row["joints"] = cell.group.dof();
    row["base"] = run(cell, n, repetitions);
    row["doubled"] = run(cell, 2 * n, repetitions);
    const Json& a = row["base"]["cycle_time_s"];
    const Json& b = row["doubled"]["cycle_time_s"];
    row["cycle_ratio_doubled_to_base"] = a.is_number() && b.is_number() ? Json(b.get<double>() / a.get<double>()) : Json(nullptr);
    out.push_back(row);
  }
  std::printf("%s\n", dump_json(out).c_str());
  return 0;
}
