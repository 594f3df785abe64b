// Sizing a layout sweep (docs/sweep.md): the cost of one variant of each shipped cell,
// and the throughput of a sweep on 1 and on all cores, measured side by side in one run.
// Each variant is the cell with another planner.seed (ELMO's random starts), planned
// and checked exactly as a sweep does. Prints JSON.
//   sweep_sizing [--variants N] [--cell NAME]...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "cellplan/json.h"
#include "cellplan/sweep.h"

namespace fs = std::filesystem;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int variants = 6;
  std::vector<std::string> only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--variants" && i + 1 < argc) variants = std::max(2, std::atoi(argv[++i]));
    else if (a == "--cell" && i + 1 < argc) only.push_back(argv[++i]);
    else {
      std::cerr << "usage: sweep_sizing [--variants N] [--cell NAME]...\n";
      return 2;
    }
  }
  std::vector<std::string> cells = {"paper_pick_place", "pick_around_obstacle", "kr6_pick_place",
                                    "ur5e_pick_place", "irb2400_pick_place", "kr6_seam_900"};
  if (!only.empty()) cells = only;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const fs::path tmp = fs::temp_directory_path() / ("cellplan_sweep_sizing_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  cellplan::Json out = cellplan::Json::object();
  out["cores"] = cores;
  out["variants_per_cell"] = variants;
  cellplan::Json rows = cellplan::Json::array();
  for (const std::string& name : cells) {
    const std::string cell = std::string(CELLPLAN_SOURCE_DIR) + "/cells/" + name + ".yaml";
    std::string seeds;
    for (int s = 1; s <= variants; ++s) seeds += (s > 1 ? ", " : "") + std::to_string(s);
    const std::string sweep = (tmp / (name + ".yaml")).string();
    std::ofstream(sweep) << "cellplan_sweep: 1\ncell: " << cell << "\nshard_size: 1\nparameters:\n"
                         << "  - {name: seed, path: planner.seed, values: [" << seeds << "]}\n";
    const cellplan::SweepSpec spec = cellplan::load_sweep(sweep);
    const std::vector<std::vector<double>> v = cellplan::sweep_variants(spec);
    // One variant at a time, one thread each: the cost of a variant.
    std::vector<double> ms;
    std::size_t deployable = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const cellplan::SweepRow r = cellplan::evaluate_variant(spec, k, v[k], 1);
      ms.push_back(r.plan_ms);
      deployable += r.deployable ? 1 : 0;
    }
    // The whole sweep with 1 thread (each plan's proposals on every core) and with a
    // variant per core, side by side.
    double wall[2] = {0, 0};
    for (int pass = 0; pass < 2; ++pass) {
      const std::string dir = (tmp / (name + "_" + std::to_string(pass))).string();
      cellplan::prepare_sweep_folder(spec, v.size(), dir);
      const auto t0 = std::chrono::steady_clock::now();
      cellplan::run_shards(spec, v, cellplan::sweep_shards(spec, v.size()), dir, pass == 0 ? 1 : cores);
      wall[pass] = seconds_since(t0);
    }
    const double med = median(ms);
    cellplan::Json row = cellplan::Json::object();
    row["cell"] = name;
    row["deployable"] = static_cast<int>(deployable);
    row["variant_ms_median"] = med;
    row["variant_ms_min"] = *std::min_element(ms.begin(), ms.end());
    row["variant_ms_max"] = *std::max_element(ms.begin(), ms.end());
    // Throughput with every core planning variants (each plan's proposals then run on
    // one thread): what a node of a cluster delivers, per core.
    const double per_core_hour = static_cast<double>(v.size()) / wall[1] * 3600.0 / cores;
    row["variants_per_hour_per_core"] = per_core_hour;
    row["sweep_s_1_thread"] = wall[0];
    row["sweep_s_all_cores"] = wall[1];
    row["speedup_all_cores"] = wall[0] / wall[1];
    // 10⁵ variants on N nodes of 32 cores at this machine's per-core throughput.
    cellplan::Json cost = cellplan::Json::object();
    for (int nodes : {1, 10, 100}) cost[std::to_string(nodes) + "_nodes_x32_cores_h"] = 1e5 / (nodes * 32 * per_core_hour);
    row["hours_for_1e5_variants"] = cost;
    rows.push_back(row);
    std::cerr << name << ": median " << med << " ms per variant\n";
  }
  out["cells"] = rows;
  std::cout << cellplan::dump_json(out) << "\n";
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}
