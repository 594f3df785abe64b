// The timing stage in the pipeline: topp by default, sotos for the paper's cells, the
// limits the cell file sets, plan.json's timing and limits, fixed-rate output, and bad
// values of every timing key through the command line.
#include "cellplan/timing.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/planner.h"
#include "test_support.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

/// The paper's cell with the time-optimal timing instead of SOTOS.
Cell paper_topp(bool acceleration) {
  Cell cell = testing::paper_cell();
  cell.planner.timing.method = TimingMethod::kTopp;
  if (acceleration) cell.planner.timing.acceleration_limits = Eigen::VectorXd::Constant(4, 2.0);
  cell.planner.dynamics.drive_moment_limits.reset();
  return cell;
}

TEST(Timing, PaperCellsKeepSotosAndItsFigures) {
  const Plan plan = plan_cell(testing::paper_cell());
  ASSERT_TRUE(plan.timing);
  EXPECT_EQ(plan.timing->method, TimingMethod::kSotos);
  EXPECT_NEAR(plan.timing->duration, 5.911, 5e-4);  // the paper-reproduction figure
}

TEST(Timing, ToppPlansThePaperCellFaster) {
  for (bool acceleration : {false, true}) {
    const Cell cell = paper_topp(acceleration);
    const Plan plan = plan_cell(cell);
    ASSERT_EQ(plan.status, PlanStatus::kSuccess);
    ASSERT_TRUE(plan.timing && plan.timing->path);
    EXPECT_LE(plan.timing->duration, acceleration ? 5.50 : 4.55);
    EXPECT_GE(plan.timing->duration, plan.timing->initial_time_scale.back());
    // The delivered motion passes every support point's configuration at its time.
    Eigen::VectorXd q, qd, qdd;
    for (std::size_t k = 0; k < plan.points.size(); ++k) {
      plan.timing->trajectory.evaluate(plan.timing->knot_of_support_point[k], q, qd, qdd);
      const Eigen::VectorXd qk = Eigen::Map<const Eigen::VectorXd>(plan.graph.config(static_cast<int>(k), plan.path.sequence[k]), 4);
      EXPECT_LT((q - qk).cwiseAbs().maxCoeff(), 1e-9);
    }
    // Exact maxima within the limits; samples agree.
    EXPECT_LE(plan.timing->max_velocity.maxCoeff(), 1 + 1e-9);
    for (const Eigen::VectorXd& v : plan.samples.qd) EXPECT_LE(v.cwiseAbs().maxCoeff(), 1 + 1e-9);
    if (acceleration) {
      EXPECT_LE(plan.timing->max_acceleration.maxCoeff(), 2 * (1 + 1e-9));
    } else {
      // Velocity limits alone: kinematic only, and said so.
      EXPECT_FALSE(plan.timing->topp.rest_to_rest);
      EXPECT_TRUE(std::any_of(plan.warnings.begin(), plan.warnings.end(),
                              [](const std::string& w) { return w.find("kinematic only") != std::string::npos; }));
    }
  }
}

TEST(Timing, CandidatesAreRankedByTheirToppDuration) {
  Cell cell = paper_topp(true);
  cell.start.reset();  // a free start: configuration 2 may win
  const Plan plan = plan_cell(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  ASSERT_GE(plan.candidates.size(), 2u);
  const double chosen = plan.candidates[static_cast<std::size_t>(plan.chosen_candidate)].duration;
  for (const CandidateTiming& c : plan.candidates) {
    if (c.respects_start) {
      EXPECT_GE(c.duration, chosen - 1e-12) << describe(c, false);
    }
  }
  EXPECT_NEAR(plan.timing->duration, chosen, 1e-12);
}

TEST(Timing, OutputPeriodSamplesAtAConstantRateEndingAtT) {
  Cell cell = paper_topp(true);
  cell.planner.timing.output_period = 0.004;
  const Plan plan = plan_cell(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  const double T = plan.timing->duration;
  const auto& t = plan.samples.t;
  EXPECT_EQ(t.size(), static_cast<std::size_t>(std::ceil(T / 0.004 - 1e-9)) + 1);
  for (std::size_t i = 0; i + 1 < t.size(); ++i) EXPECT_NEAR(t[i + 1] - t[i], 0.004, 1e-12);
  EXPECT_EQ(t.back(), T);
  EXPECT_NEAR(T / 0.004, std::round(T / 0.004), 1e-9);
}

TEST(Timing, TorqueLimitsComeFromTheUrdfByDefault) {
  const Cell cell = load_cell(testing::source_path("cells/pick_around_obstacle.yaml"));
  EXPECT_EQ(cell.planner.timing.method, TimingMethod::kTopp);
  EXPECT_EQ(cell.planner.dynamics.limit_source, TorqueLimitSource::kUrdf);
  ASSERT_TRUE(cell.planner.dynamics.drive_moment_limits);
  EXPECT_EQ(*cell.planner.dynamics.drive_moment_limits, cell.group.limits.effort());
}

class TimingCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }

  /// The paper's cell (absolute paths) with its planner section replaced.
  std::string cell_with_planner(const std::string& planner) {
    std::string t = testing::read_file(testing::source_path("cells/paper_pick_place.yaml"));
    auto rep = [&](const std::string& from, const std::string& to) { t.replace(t.find(from), from.size(), to); };
    rep("urdf: robots/paper_arm.urdf", "urdf: " + testing::source_path("cells/robots/paper_arm.urdf"));
    rep("mesh: ../meshes/tray.stl", "mesh: " + testing::source_path("meshes/tray.stl"));
    rep("mesh: ../meshes/obstacle.stl", "mesh: " + testing::source_path("meshes/obstacle.stl"));
    t = t.substr(0, t.find("planner:")) + "planner:\n" + planner;
    const std::string path = dir_ + "/cell.yaml";
    std::ofstream(path) << t;
    return path;
  }
  int plan(const std::string& cell, std::string* output) {
    return testing::run_command(std::string(CELLPLAN_BINARY) + " plan '" + cell + "' --out '" + dir_ + "/out'", output);
  }
  void expect_bad(const std::string& planner, const std::string& field, const std::string& says) {
    std::string out;
    EXPECT_EQ(plan(cell_with_planner(planner), &out), 2) << out;
    EXPECT_NE(out.find("cell.yaml:"), std::string::npos) << out;
    EXPECT_NE(out.find(field), std::string::npos) << out;
    EXPECT_NE(out.find(says), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir_ + "/out"));
  }
  std::string dir_;
};

TEST_F(TimingCli, BadTimingValuesAreBadInput) {
  expect_bad("  timing: {method: fast}\n", "planner.timing.method", "expected topp or sotos");
  expect_bad("  timing: {rule: exceedance}\n", "planner.timing.rule", "sotos only");
  expect_bad("  timing: {method: sotos, grid_intervals: 100}\n", "planner.timing.grid_intervals", "topp only");
  expect_bad("  timing: {output_period: 0}\n", "planner.timing.output_period", "between");
  expect_bad("  timing: {output_period: 0.01, output_samples: 5}\n", "planner.timing.output_samples", "not both");
  expect_bad("  acceleration_limits: [2, 0, 2, 2]\n", "planner.acceleration_limits[1]", "positive");
  expect_bad("  jerk_limits: [10, 10, -1, 10]\n", "planner.jerk_limits[2]", "positive");
  expect_bad("  jerk_limits: [10, 10, 10]\n", "planner.jerk_limits", "expected 4 values");
  expect_bad("  timing: {method: sotos}\n  jerk_limits: [10, 10, 10, 10]\n", "planner.jerk_limits", "topp");
  expect_bad("  torque_limits: [60, 80, 0, 10]\n", "planner.torque_limits[2]", "positive");
  expect_bad("  torque_limits: effort\n", "planner.torque_limits", "expected urdf, none or a list");
  expect_bad("  velocity_limits: [1, 1, -1, 1]\n", "planner.velocity_limits[2]", "positive");
}

TEST_F(TimingCli, PlanJsonReportsTheTimingAndItsExactMaxima) {
  std::string out;
  const std::string cell = cell_with_planner(
      "  velocity_limits: [1, 1, 1, 1]\n  acceleration_limits: [2, 2, 2, 2]\n  jerk_limits: [40, 40, 40, 40]\n"
      "  timing: {output_period: 0.008}\n");
  ASSERT_EQ(plan(cell, &out), 0) << out;
  Json json = testing::read_json(dir_ + "/out/plan.json");
  Json& timing = json["timing"];
  Json& limits = json["limits"];
  EXPECT_EQ(timing["method"], "topp");
  EXPECT_EQ(timing["output_period"], 0.008);
  EXPECT_FALSE(timing["active_limits"].empty());
  EXPECT_TRUE(timing.contains("jerk_window"));
  EXPECT_EQ(limits["torque_limits"], "urdf");
  EXPECT_EQ(limits["acceleration_continuous"], true);
  for (const char* key : {"max_jerk", "jerk_ratio", "drive_moment_ratio"}) {
    ASSERT_EQ(limits[key].size(), 4u) << key;
    if (std::string(key).find("ratio") != std::string::npos) {
      for (const Json& r : limits[key]) EXPECT_LE(r.get<double>(), 1.0 + 1e-9) << key;  // every limit met
    }
  }
  // trajectory.csv: every number finite, a sample every 8 ms.
  const testing::CsvTable csv = testing::read_csv(dir_ + "/out/trajectory.csv");
  ASSERT_GT(csv.rows.size(), 100u);
  const int t = csv.column("t");
  for (std::size_t i = 1; i < csv.rows.size(); ++i) {
    EXPECT_NEAR(std::stod(csv.rows[i][static_cast<std::size_t>(t)]) - std::stod(csv.rows[i - 1][static_cast<std::size_t>(t)]), 0.008, 1e-9);
  }
  for (const auto& row : csv.rows) {
    for (const std::string& cellv : row) ASSERT_TRUE(std::isfinite(std::stod(cellv))) << cellv;
  }
}

TEST_F(TimingCli, VelocityOnlyTrajectoryHoldsOnlyFiniteNumbers) {
  std::string out;
  const std::string cell = cell_with_planner("  velocity_limits: [1, 1, 1, 1]\n  torque_limits: none\n");
  ASSERT_EQ(plan(cell, &out), 0) << out;
  EXPECT_NE(out.find("kinematic only"), std::string::npos) << out;
  Json json = testing::read_json(dir_ + "/out/plan.json");
  EXPECT_EQ(json["timing"]["velocity_jumps_at_ends"], true);
  const testing::CsvTable csv = testing::read_csv(dir_ + "/out/trajectory.csv");
  for (const auto& row : csv.rows) {
    for (const std::string& v : row) ASSERT_TRUE(std::isfinite(std::stod(v))) << v;
  }
}

}  // namespace
}  // namespace cellplan
