#include "cellplan/bench_report.h"

#include <algorithm>
#include <iomanip>
#include <map>
#include <sstream>

namespace cellplan {

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}
}  // namespace

BenchReport bench_report(const std::string& cell_name, const std::vector<Plan>& plans, double load_ms, double scene_ms) {
  BenchReport r;
  r.cell = cell_name;
  r.repeat = static_cast<int>(plans.size());
  r.load_ms = load_ms;
  r.scene_ms = scene_ms;
  if (plans.empty()) return r;
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> samples, cpu;
  for (const Plan& p : plans) {
    for (const StageTiming& t : p.timings) {
      if (!samples.count(t.stage)) order.push_back(t.stage);
      samples[t.stage].push_back(t.ms);
      cpu[t.stage].push_back(t.cpu_ms);
    }
  }
  for (const std::string& s : order) {
    const auto& v = samples[s];
    const auto& c = cpu[s];
    r.stages.push_back({s, median(v), *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end()), median(c),
                        *std::min_element(c.begin(), c.end()), *std::max_element(c.begin(), c.end())});
  }
  const Plan& p = plans.back();
  r.status = to_string(p.status);
  r.support_points = static_cast<int>(p.points.size());
  for (const SupportPointResult& s : p.points) {
    r.inserted += s.point.inserted ? 1 : 0;
    r.proposed += s.point.curve == CurveKind::kTraced && !s.point.inserted ? 1 : 0;
    r.configurations += static_cast<int>(s.ik.configurations.size());
  }
  r.edges = p.collision.edges_in_graph;
  if (r.edges == 0) {
    for (int k = 0; k + 1 < p.graph.num_layers(); ++k) r.edges += static_cast<long long>(p.graph.layer_size(k)) * p.graph.layer_size(k + 1);
  }
  r.node_checks = p.collision.node_checks;
  r.edge_checks = p.collision.edge_checks;
  r.trajectory_checks = p.collision.path_checks;
  r.distance_queries = p.collision.distance_queries;
  r.cycle_time = p.timing ? p.timing->trajectory.duration() : 0.0;
  return r;
}

std::string bench_table(const BenchReport& r) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3);
  out << "cell " << r.cell << ": " << r.repeat << " plans, status " << r.status << ", cycle time " << r.cycle_time << " s\n";
  out << "once: load " << r.load_ms << " ms, collision scene " << r.scene_ms << " ms\n\n";
  // Wall clock, then the process's CPU time: on a shared machine the first reads long
  // when the plan waits for a core, the second does not.
  out << std::left << std::setw(18) << "stage" << std::right << std::setw(12) << "median ms" << std::setw(12) << "min ms"
      << std::setw(12) << "max ms" << std::setw(14) << "median cpu ms" << std::setw(12) << "min cpu ms" << "\n";
  for (const StageStats& s : r.stages) {
    out << std::left << std::setw(18) << s.stage << std::right << std::setw(12) << s.median << std::setw(12) << s.min
        << std::setw(12) << s.max << std::setw(14) << s.cpu_median << std::setw(12) << s.cpu_min << "\n";
  }
  out << "\nsupport points " << r.support_points << " (" << r.inserted << " inserted, " << r.proposed << " proposed), configurations "
      << r.configurations << ", edges " << r.edges << "\ncollision: " << r.node_checks << " node checks, " << r.edge_checks
      << " edge checks, " << r.trajectory_checks << " trajectory checks, " << r.distance_queries << " distance queries\n";
  return out.str();
}

Json bench_to_json(const BenchReport& r) {
  Json j = Json::object();
  j["cell"] = r.cell;
  j["repeat"] = r.repeat;
  j["status"] = r.status;
  j["cycle_time"] = r.cycle_time;
  j["load_ms"] = r.load_ms;
  j["scene_ms"] = r.scene_ms;
  // Per stage {median, min, max} of one clock: the wall clock, then the CPU time.
  auto per_stage = [&](double StageStats::*median, double StageStats::*min, double StageStats::*max) {
    Json stages = Json::object();
    for (const StageStats& s : r.stages) {
      Json o = Json::object();
      o["median"] = s.*median;
      o["min"] = s.*min;
      o["max"] = s.*max;
      stages[s.stage] = o;
    }
    return stages;
  };
  j["stages_ms"] = per_stage(&StageStats::median, &StageStats::min, &StageStats::max);
  j["stages_cpu_ms"] = per_stage(&StageStats::cpu_median, &StageStats::cpu_min, &StageStats::cpu_max);
  Json c = Json::object();
  c["support_points"] = r.support_points;
  c["inserted"] = r.inserted;
  c["proposed"] = r.proposed;
  c["configurations"] = r.configurations;
  c["edges"] = r.edges;
  c["node_checks"] = r.node_checks;
  c["edge_checks"] = r.edge_checks;
  c["trajectory_checks"] = r.trajectory_checks;
  c["distance_queries"] = r.distance_queries;
  j["counts"] = c;
  return j;
}

}  // namespace cellplan
