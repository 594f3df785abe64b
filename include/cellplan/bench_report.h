// `cellplan bench`: the whole plan of a cell N times, per stage median/min/max.
#pragma once

#include <string>
#include <vector>

#include "cellplan/json.h"
#include "cellplan/planner.h"

namespace cellplan {

struct StageStats {
  std::string stage;
  double median = 0, min = 0, max = 0;              ///< wall-clock ms
  double cpu_median = 0, cpu_min = 0, cpu_max = 0;  ///< CPU ms of the process (all threads)
};

struct BenchReport {
  std::string cell;
  int repeat = 0;
  double load_ms = 0, scene_ms = 0;   ///< once: cell loading, collision scene construction
  std::vector<StageStats> stages;     ///< in the pipeline's order, "total" last
  // Counts of the (deterministic) plan.
  int support_points = 0, inserted = 0, proposed = 0;
  int configurations = 0;
  long long edges = 0, node_checks = 0, edge_checks = 0, trajectory_checks = 0, distance_queries = 0;
  std::string status;
  double cycle_time = 0;
};

/// Aggregates the timings of repeated plans of one cell.
BenchReport bench_report(const std::string& cell_name, const std::vector<Plan>& plans, double load_ms, double scene_ms);

std::string bench_table(const BenchReport& report);
Json bench_to_json(const BenchReport& report);

}  // namespace cellplan
