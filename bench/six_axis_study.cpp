// Completeness and speed of the numeric ELMO against the analytic OPW solver on seeded
// random reachable poses of each six-axis robot in cells/robots/:
//   build/bench/six_axis_study [poses] [ik] [seed]   (default 10 000, {}, 2026; JSON on stdout)
// `ik` (optional) is a YAML flow map of planner.ik keys for the numeric search, e.g.
// "{starts_per_region: 1}", to measure a setting against the defaults.
// recall = the share of the analytic in-limit solutions (every 2π copy) that the numeric
// search also finds, to 1e-6 rad; recall_regular leaves out the analytic solutions flagged
// singular (σ_min/σ_max < 1e-6), where the numeric set is a sample of what is, to the
// tolerance of F, a continuum. Times are the thread's CPU time (the machines are
// shared): the mean per pose, and for the numeric search also the median.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <time.h>

#include "cellplan/cell_loader.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/json.h"

using namespace cellplan;

namespace {
double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e6 * static_cast<double>(t.tv_sec) + 1e-3 * static_cast<double>(t.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  const int poses = argc > 1 ? std::atoi(argv[1]) : 10000;
  const std::string ik_keys = argc > 2 ? argv[2] : "{}";
  // The search's constants were chosen on the default seed's poses; another seed draws
  // poses they were not chosen on.
  const std::uint64_t seed = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 2026;
  const std::string dir = "/tmp/cellplan_six_axis_study";
  std::system(("mkdir -p " + dir).c_str());
  struct Robot {
    const char* urdf;
    const char* ik;
  };
  const Robot robots[] = {
      {"kuka_kr6_r700_sixx.urdf", "{solver: opw, a1: 0.025, a2: -0.035, b: 0, c1: 0.400, c2: 0.315, c3: 0.365, c4: 0.080, "
                                  "offsets: [0, -1.5707963267948966, 0, 0, 0, 0], signs: [-1, 1, 1, -1, 1, -1]}"},
      {"abb_irb2400.urdf", "{solver: opw, a1: 0.100, a2: -0.135, b: 0, c1: 0.615, c2: 0.705, c3: 0.755, c4: 0.085, "
                           "offsets: [0, 0, -1.5707963267948966, 0, 0, 0], signs: [1, 1, 1, 1, 1, 1]}"}};
  Json out = Json::array();
  for (const Robot& r : robots) {
    const std::string path = dir + "/" + r.urdf + ".yaml";
    std::ofstream(path) << "cellplan: 1\nrobot:\n  urdf: " << CELLPLAN_SOURCE_DIR << "/cells/robots/" << r.urdf
                        << "\n  tool_link: tool0\n  ik: " << r.ik
                        << "\nplanner:\n  ik: " << ik_keys << "\ntask:\n  coordinates: cartesian\n  orientation: rpy\n  points:\n    - {x: 0.5, y: 0, z: 0.5, rpy: [3.14159, 0, 0]}\n";
    const Cell cell = load_cell(path);
    const auto& opw = dynamic_cast<const OpwIkSolver&>(*cell.ik_solver);
    Rng rng(seed);
    long analytic = 0, matched = 0, near_limit_misses = 0, away = 0, away_matched = 0, regular = 0,
         regular_matched = 0;
    long long searches = 0, iterations = 0;
    double t_analytic = 0, t_numeric = 0, t_opw = 0;
    std::vector<double> numeric_per_pose;
    std::vector<Pose, Eigen::aligned_allocator<Pose>> poses_W;
    for (int t = 0; t < poses; ++t) {
      Eigen::VectorXd q(6);
      for (int a = 0; a < 6; ++a) q[a] = rng.uniform(cell.group.limits.lower()[a], cell.group.limits.upper()[a]);
      const Pose X = tool_pose(cell.robot, cell.group, q);
      PoseTarget target;
      target.p_WT = X.translation();
      target.R_WT = X.linear();
      Rng r1(static_cast<std::uint64_t>(t)), r2(static_cast<std::uint64_t>(t));
      poses_W.push_back(X);
      const double t1 = thread_cpu_us();
      const IkResult a = opw.solve(cell.robot, cell.group, target, cell.planner.ik, {}, r1);
      const double t2 = thread_cpu_us();
      const IkResult b = ik_all_solutions(cell.robot, cell.group, target, cell.planner.ik, {}, r2);
      const double t3 = thread_cpu_us();
      searches += b.local_searches;
      iterations += b.iterations;
      t_analytic += t2 - t1;
      t_numeric += t3 - t2;
      numeric_per_pose.push_back(t3 - t2);
      for (const Configuration& c : a.configurations) {
        ++analytic;
        bool found = false;
        for (const Configuration& d : b.configurations) found |= (c.q - d.q).cwiseAbs().maxCoeff() < 1e-6;
        bool near = false;
        for (int k = 0; k < 6; ++k) near |= c.q[k] - cell.group.limits.lower()[k] < 0.05 || cell.group.limits.upper()[k] - c.q[k] < 0.05;
        away += near ? 0 : 1;
        away_matched += !near && found ? 1 : 0;
        matched += found ? 1 : 0;
        regular += c.singular ? 0 : 1;
        regular_matched += !c.singular && found ? 1 : 0;
        near_limit_misses += near && !found ? 1 : 0;
      }
    }
    {  // the bare closed form, timed as one batch (a call is under the clock's resolution)
      double sink = 0;
      const double t0 = thread_cpu_us();
      for (const Pose& X : poses_W) sink += opw_inverse(opw.parameters(), X)[0].q[0];
      t_opw = thread_cpu_us() - t0;
      if (sink == 1234.5) std::puts("");
    }
    Json o = Json::object();
    o["robot"] = cell.robot.name;
    o["poses"] = poses;
    o["seed"] = static_cast<long long>(seed);
    o["analytic_solutions"] = static_cast<long long>(analytic);
    o["found_by_numeric"] = static_cast<long long>(matched);
    o["recall"] = static_cast<double>(matched) / static_cast<double>(analytic);
    o["recall_regular"] = static_cast<double>(regular_matched) / static_cast<double>(regular);
    o["singular_analytic_solutions"] = static_cast<long long>(analytic - regular);
    o["misses_within_0.05_rad_of_a_limit"] = static_cast<long long>(near_limit_misses);
    o["recall_away_from_limits"] = static_cast<double>(away_matched) / static_cast<double>(away);
    o["local_searches_per_pose"] = static_cast<double>(searches) / poses;
    o["iterations_per_pose"] = static_cast<double>(iterations) / poses;
    o["opw_inverse_us"] = t_opw / poses;
    o["analytic_elmo_us"] = t_analytic / poses;
    o["numeric_elmo_us"] = t_numeric / poses;
    std::nth_element(numeric_per_pose.begin(), numeric_per_pose.begin() + poses / 2, numeric_per_pose.end());
    o["numeric_elmo_median_us"] = numeric_per_pose[static_cast<std::size_t>(poses / 2)];
    out.push_back(o);
  }
  std::fputs(cellplan::dump_json(out).c_str(), stdout);
  return 0;
}
