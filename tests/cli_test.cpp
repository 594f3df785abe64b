// The command line end to end: exit status, messages, outputs, determinism.
#include <algorithm>
#include <filesystem>
#include <set>
#include <fstream>
#include <sstream>

#include <thread>

#include <gtest/gtest-spi.h>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

using testing::paper_cell_text;
using testing::read_file;

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  if (pos == std::string::npos) throw std::runtime_error("no '" + from + "'");
  return s.replace(pos, from.size(), to);
}

/// "cell.yaml:N:" for the line of the first occurrence of needle in text.
std::string at_line_of(const std::string& text, const std::string& needle) {
  const auto pos = text.find(needle);
  if (pos == std::string::npos) throw std::runtime_error("no '" + needle + "'");
  return "cell.yaml:" + std::to_string(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n') + 1) + ":";
}

struct CliRun {
  int status;
  std::string output;
};

CliRun plan(const std::string& cell, const std::string& out, const std::string& extra = "") {
  CliRun r;
  r.status = testing::run_command(std::string(CELLPLAN_BINARY) + " plan '" + cell + "' --out '" + out + "' " + extra, &r.output);
  return r;
}

/// A shipped cell's text with its robot and mesh paths made absolute, to be written anywhere.
std::string shipped_cell(const std::string& name) {
  std::string text = read_file(testing::source_path("cells/" + name + ".yaml"));
  for (const std::string rel : {"robots/", "../meshes/"}) {
    for (auto pos = text.find(": " + rel); pos != std::string::npos; pos = text.find(": " + rel, pos + 1)) {
      text.replace(pos + 2, rel.size(), testing::source_path("cells/" + rel));
    }
  }
  return text;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p) << text;
    return p;
  }
  /// Bad input: exit 2, one line naming file, line and field, and no output at all.
  void expect_bad_input(const std::string& text, const std::string& location, const std::string& field) {
    const std::string cell = write("cell.yaml", text);
    const std::string out = dir_ + "/out";
    const CliRun r = plan(cell, out);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(location), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(field), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << "output written on bad input";
  }
  std::string dir_;
};

TEST_F(Cli, VersionAndATrajectoryThatEndsAtTheCycleTimeThroughTheLastDwell) {
  std::string out;
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " --version", &out), 0);
  EXPECT_TRUE(std::regex_match(out, std::regex("cellplan [0-9]+\\.[0-9]+\\.[0-9]+\n"))) << out;
  // The UR5e cell ends with the gripper opening at the place (0.2 s at rest).
  const CliRun r = plan(testing::source_path("cells/ur5e_pick_place.yaml"), dir_ + "/ur5e", "--quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  const Json json = testing::read_json(dir_ + "/ur5e/plan.json");
  const testing::CsvTable csv = testing::read_csv(dir_ + "/ur5e/trajectory.csv");
  ASSERT_FALSE(csv.rows.empty());
  const double T = json["duration"].get<double>();
  EXPECT_EQ(std::stod(csv.rows.back()[0]), T) << "the last row is at T";
  // Through the final dwell the robot rests: every row after the arrival has q̇ = 0.
  const double arrival = json["time_scale"].back().get<double>();
  ASSERT_LT(arrival, T - 0.1);
  int rows_in_dwell = 0;
  for (const auto& row : csv.rows) {
    if (std::stod(row[0]) <= arrival) continue;
    ++rows_in_dwell;
    for (int a = 1; a <= 6; ++a) EXPECT_EQ(std::stod(row[static_cast<std::size_t>(csv.column("qd" + std::to_string(a)))]), 0.0) << row[0];
  }
  EXPECT_GT(rows_in_dwell, 1);
}

TEST_F(Cli, PlansThePaperCell) {
  const std::string out = dir_ + "/paper";
  const CliRun r = plan(testing::source_path("cells/paper_pick_place.yaml"), out);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("planned sequence (configuration per point): 1 1 1 1 1 1 1 1 1 1 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cycle time"), std::string::npos) << r.output;
  Json json = testing::read_json(out + "/plan.json");
  EXPECT_EQ(json["dof"], 4);
  EXPECT_EQ(json["joint_names"], Json({"q1", "q2", "q3", "q4"}));
  EXPECT_EQ(json["status"], "success");
  EXPECT_EQ(json["metric"], "time");
  EXPECT_EQ(json["sequence"], Json(std::vector<int>(11, 0)));
  ASSERT_EQ(json["support_points"].size(), 11u);
  for (Json& p : json["support_points"]) {
    EXPECT_TRUE(p["lambda"].is_number() && p["position"].size() == 3) << p["label"];
    EXPECT_EQ(p["inserted"], false);
    EXPECT_FALSE(p["configurations"].empty());
  }
  EXPECT_GT(json["path_cost"].get<double>(), 0.0);
  EXPECT_GT(json["duration"].get<double>(), 0.0);
  EXPECT_EQ(json["time_scale"].size(), 11u);
  for (const char* key : {"stretch_iterations", "peak_torque", "candidates", "timings_ms"}) {
    EXPECT_FALSE(json[key].is_null()) << key;
  }
  EXPECT_EQ(json["limits"]["velocity_ratio"].size(), 4u);
  EXPECT_EQ(json["torque_exceedances"], Json::array());
  // trajectory.csv: the SPEC header plus power, N = 10 samples per interval and T.
  const std::string csv = read_file(out + "/trajectory.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,qdd1,qdd2,qdd3,qdd4,tau1,tau2,tau3,tau4,power1,power2,power3,power4");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 10 * 10 + 1);
  // Exactly the run's files and its manifest; no temporary file or folder is left behind.
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(out)) files.insert(e.path().filename().string());
  EXPECT_EQ(files, (std::set<std::string>{".cellplan-output", "plan.json", "check.json", "trajectory.csv", "trajectory.json", "report.html", "report_data.js",
                                          "three.min.js", "OrbitControls.js"}));
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(".cellplan-tmp-"), std::string::npos) << e.path();
  }
}

TEST_F(Cli, SameCellAndSeedGiveTheSamePlanBitForBit) {
  const std::string cell = testing::source_path("cells/paper_pick_place.yaml");
  ASSERT_EQ(plan(cell, dir_ + "/a", "--seed 5").status, 0);
  ASSERT_EQ(plan(cell, dir_ + "/b", "--seed 5").status, 0);
  // Everything but the wall-clock stage times, bit for bit (numbers as written).
  auto strip = [](std::string s) { return s.substr(0, s.find("\"timings_ms\"")); };
  const std::string a = read_file(dir_ + "/a/plan.json"), b = read_file(dir_ + "/b/plan.json");
  ASSERT_TRUE(testing::parse_json(a).contains("timings_ms"));
  EXPECT_EQ(strip(a), strip(b));
  // Another seed finds the same configurations (to rounding) and the same sequence.
  ASSERT_EQ(plan(cell, dir_ + "/c", "--seed 6 --quiet").status, 0);
  const Json seq(std::vector<int>(11, 0));
  EXPECT_EQ(testing::parse_json(a)["sequence"], seq);
  EXPECT_EQ(testing::read_json(dir_ + "/c/plan.json")["sequence"], seq);
}

TEST_F(Cli, MetricOption) {
  const CliRun r = plan(testing::source_path("cells/paper_pick_place.yaml"), dir_ + "/e", "--metric energy --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(r.output.empty()) << r.output;
  EXPECT_EQ(testing::read_json(dir_ + "/e/plan.json")["metric"], "energy");
  const CliRun bad = plan(testing::source_path("cells/paper_pick_place.yaml"), dir_ + "/f", "--metric speed");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--metric"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_ + "/f"));
}

TEST_F(Cli, MalformedYaml) {
  expect_bad_input(replace(paper_cell_text(), "  tool_link: tip\n", "  tool_link: [tip\n"), "cell.yaml:", "malformed YAML");
}

TEST_F(Cli, UnknownKey) {
  const std::string t = replace(paper_cell_text(), "  seed: 1\n", "  seed: 1\n  sede: 2\n");
  expect_bad_input(t, at_line_of(t, "sede"), "planner.sede");
}

TEST_F(Cli, MissingUrdf) {
  const std::string t = replace(paper_cell_text(), testing::source_path("cells/robots/paper_arm.urdf"), "robots/none.urdf");
  expect_bad_input(t, at_line_of(t, "robots/none.urdf"), "robot.urdf");
}

TEST_F(Cli, MissingMesh) {
  const std::string t = replace(paper_cell_text(), testing::source_path("meshes/obstacle.stl"), "obstacle.stl");
  expect_bad_input(t, at_line_of(t, "mesh: obstacle.stl"), "objects[1].mesh");
}

TEST_F(Cli, NanCoordinate) {
  const std::string t = replace(paper_cell_text(), "{r: 0.28,  zeta: 0.30", "{r: 0.28,  zeta: .nan");
  expect_bad_input(t, at_line_of(t, ".nan"), "task.points[4].zeta");
}

TEST_F(Cli, NonNumericCoordinate) {
  const std::string t = replace(paper_cell_text(), "{r: 0.28,  zeta: 0.30", "{r: abc,  zeta: 0.30");
  expect_bad_input(t, at_line_of(t, "abc"), "task.points[4].r");
}

TEST_F(Cli, InvertedJointLimits) {
  std::string urdf = read_file(testing::source_path("cells/robots/paper_arm.urdf"));
  for (auto pos = urdf.find("../../meshes/"); pos != std::string::npos; pos = urdf.find("../../meshes/")) {
    urdf.replace(pos, 13, testing::meshes_from_temp_dir());  // the copy lives elsewhere
  }
  urdf = replace(urdf, R"(<limit lower="0" upper="6.283185307179586" velocity="2.0" effort="40"/>)",
                 R"(<limit lower="6.283185307179586" upper="0" velocity="2.0" effort="40"/>)");
  const std::string urdf_path = write("arm.urdf", urdf);
  expect_bad_input(replace(paper_cell_text(), testing::source_path("cells/robots/paper_arm.urdf"), urdf_path),
                   "arm.urdf:", "joint 'q3'");
}

TEST_F(Cli, ToolLinkNotInUrdf) {
  const std::string t = replace(paper_cell_text(), "  tool_link: tip\n", "  tool_link: gripper\n");
  expect_bad_input(t, at_line_of(t, "tool_link: gripper"), "robot.tool_link");
}

TEST_F(Cli, EmptyPointList) {
  std::string t = paper_cell_text();
  const auto a = t.find("  points:\n"), b = t.find("  # The robot's current");
  t = t.substr(0, a) + "  points: []\n" + t.substr(b);
  t = replace(t, "  start: [1.0472, -0.8321, 3.8322, 1.7121]\n", "");
  expect_bad_input(t, "cell.yaml:", "task.points");
}

TEST_F(Cli, ZeroOrNegativeLimits) {
  std::string t = replace(paper_cell_text(), "velocity_limits: [1, 1, 1, 1]", "velocity_limits: [1, 0, 1, 1]");
  expect_bad_input(t, at_line_of(t, "velocity_limits: [1, 0"), "planner.velocity_limits[1]");
  t = replace(paper_cell_text(), "  seed: 1\n", "  seed: 1\n  acceleration_limits: [1, 1, -2, 1]\n");
  expect_bad_input(t, at_line_of(t, "acceleration_limits"), "planner.acceleration_limits[2]");
  t = replace(paper_cell_text(), "  seed: 1\n", "  seed: 1\n  timing: {stretch: 1.0}\n");
  expect_bad_input(t, at_line_of(t, "stretch: 1.0"), "planner.timing.stretch");
}

TEST_F(Cli, RepeatedSupportPointIsMergedWithANote) {
  std::string t = paper_cell_text();
  const std::string p2 = "    - {r: 0.40,  zeta: 0.20, theta: 1.0471975511965976, chi: 0}                   # P2\n";
  t = replace(t, p2, p2 + p2);
  const CliRun r = plan(write("repeat.yaml", t), dir_ + "/repeat");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("same configuration; merged into one knot"), std::string::npos) << r.output;
}

TEST_F(Cli, BadMeshIsBadInput) {
  const std::string garbage = write("broken.stl", "not a mesh at all\n");
  const std::string t = replace(paper_cell_text(), testing::source_path("meshes/obstacle.stl"), garbage);
  expect_bad_input(t, at_line_of(t, "broken.stl"), "objects[1].mesh");
  const std::string empty = write("empty.stl", "solid e\nendsolid e\n");
  const std::string u = replace(paper_cell_text(), testing::source_path("meshes/obstacle.stl"), empty);
  expect_bad_input(u, at_line_of(u, "empty.stl"), "objects[1].mesh");
}

TEST_F(Cli, UnknownObjectKeyAndUnknownAllowedBody) {
  std::string t = replace(paper_cell_text(), "  - name: obstacle\n", "  - name: obstacle\n    colour: red\n");
  expect_bad_input(t, at_line_of(t, "colour"), "objects[1].colour");
  t = replace(paper_cell_text(), "  seed: 1\n", "  seed: 1\n  collision: {allowed: [[hand, shelf]]}\n");
  expect_bad_input(t, at_line_of(t, "shelf"), "planner.collision.allowed[0][1]");
}

TEST_F(Cli, PlanReportsCollisionChecks) {
  const CliRun r = plan(testing::source_path("cells/paper_pick_place.yaml"), dir_ + "/col");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("collision: 22 node checks"), std::string::npos) << r.output;
  Json json = testing::read_json(dir_ + "/col/plan.json");
  Json& col = json["collision"];
  EXPECT_EQ(col["checked"], true);
  EXPECT_EQ(col["node_checks"], 22);
  EXPECT_GT(col["edge_checks"].get<int>(), 0);
  EXPECT_GT(col["min_clearance"]["distance"].get<double>(), 0.0);
  for (Json& p : json["support_points"]) EXPECT_EQ(p["feasible"], Json({true, true})) << p["label"];
  EXPECT_EQ(json["insertions"], 0);
}

// The strict parser the tests read outputs with does refuse a key twice and bad syntax.
TEST(StrictJson, ADuplicateKeyOrASyntaxErrorFails) {
  EXPECT_NONFATAL_FAILURE(testing::parse_json("{\"a\": 1, \"b\": {\"c\": 1, \"c\": 2}}", "doc"), "key \"c\" twice");
  EXPECT_NONFATAL_FAILURE(testing::parse_json("{\"a\": [1, 2}", "doc"), "doc: not JSON");
  EXPECT_EQ(testing::parse_json("{\"a\": {\"c\": 1}, \"b\": {\"c\": 2}}")["b"]["c"], 2);  // same key, other objects
}

// Every JSON the command writes parses with a strict parser: no syntax error, no key twice
// in one object (testing::parse_json), and the documents hold what they are for.
TEST_F(Cli, EveryJsonOutputParsesStrictly) {
  const std::string bin = CELLPLAN_BINARY, cell = testing::source_path("cells/pick_around_obstacle.yaml");
  ASSERT_EQ(plan(cell, dir_ + "/p", "--quiet").status, 0);
  Json plan_json = testing::read_json(dir_ + "/p/plan.json");
  EXPECT_EQ(plan_json["status"], "success");
  Json trajectory = testing::read_json(dir_ + "/p/trajectory.json");
  EXPECT_TRUE(trajectory.is_object() && !trajectory.empty());
  Json report = testing::read_json(dir_ + "/p/report_data.js");
  EXPECT_EQ(report["cell"], plan_json["cell"]);
  std::string out;
  ASSERT_EQ(testing::run_command(bin + " check --json " + cell, &out), 0) << out;
  EXPECT_EQ(testing::parse_json(out, "check --json")["deployable"], true);
  ASSERT_EQ(testing::run_command(bin + " bench --json --repeat 2 " + cell, &out), 0) << out;
  EXPECT_TRUE(testing::parse_json(out, "bench --json").is_object());
  ASSERT_EQ(testing::run_command(bin + " workspace --quiet --samples 2000 --out " + dir_ + "/w " + cell, &out), 0) << out;
  EXPECT_TRUE(testing::read_json(dir_ + "/w/workspace.json").is_object());
}

TEST_F(Cli, CheckGivesTheVerdict) {
  std::string out;
  const std::string bin = CELLPLAN_BINARY;
  EXPECT_EQ(testing::run_command(bin + " check " + testing::source_path("cells/paper_pick_place.yaml"), &out), 0) << out;
  EXPECT_NE(out.find("verdict: DEPLOYABLE"), std::string::npos) << out;
  EXPECT_NE(out.find("minimum clearance"), std::string::npos) << out;
  EXPECT_NE(out.find("margin to lower"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command(bin + " check --json " + testing::source_path("cells/paper_pick_place.yaml"), &out), 0);
  Json verdict = testing::parse_json(out, "check --json");
  EXPECT_EQ(verdict["deployable"], true) << out;
  EXPECT_GT(verdict["cycle_time"].get<double>(), 0.0) << out;
  // The closest approach is one record in both outputs: the same keys and values as plan.json's.
  ASSERT_EQ(plan(testing::source_path("cells/paper_pick_place.yaml"), dir_ + "/check", "--quiet").status, 0);
  EXPECT_EQ(verdict["min_clearance"], testing::read_json(dir_ + "/check/plan.json")["collision"]["min_clearance"]);
  for (const char* key : {"body_a", "body_b", "distance", "time"}) EXPECT_TRUE(verdict["min_clearance"].contains(key)) << key;

  // Not deployable: an unreachable point (exit 1, the point named), a blocked task.
  const std::string far = write("far.yaml", replace(paper_cell_text(), "{r: 0.28,  zeta: 0.40", "{r: 0.90,  zeta: 0.40"));
  EXPECT_EQ(testing::run_command(bin + " check " + far, &out), 1) << out;
  EXPECT_NE(out.find("NOT DEPLOYABLE"), std::string::npos) << out;
  EXPECT_NE(out.find("no: outside workspace"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command(bin + " check --json " + far, &out), 1) << out;
  EXPECT_EQ(testing::parse_json(out, "check --json")["deployable"], false) << out;
  // A drive too weak for the motion: not deployable, the drive named.
  std::string urdf = read_file(testing::source_path("cells/robots/paper_arm.urdf"));
  for (auto pos = urdf.find("../../meshes/"); pos != std::string::npos; pos = urdf.find("../../meshes/")) {
    urdf.replace(pos, 13, testing::meshes_from_temp_dir());
  }
  urdf = replace(urdf, R"(velocity="2.0" effort="80")", R"(velocity="2.0" effort="5")");
  const std::string weak = write("weak.yaml", replace(paper_cell_text(), testing::source_path("cells/robots/paper_arm.urdf"), write("weak.urdf", urdf)));
  EXPECT_EQ(testing::run_command(bin + " check " + weak, &out), 1) << out;
  EXPECT_NE(out.find("drive q2 exceeds its effort limit"), std::string::npos) << out;
  // Bad input stays exit 2.
  EXPECT_EQ(testing::run_command(bin + " check /nonexistent.yaml", &out), 2);
}

TEST_F(Cli, CheckStatesItsClearancesListsTheClosestApproachesAndWarnsOfNearMisses) {
  std::string out;
  const std::string bin = CELLPLAN_BINARY;
  const std::string cell = testing::source_path("cells/pick_around_obstacle.yaml");
  ASSERT_EQ(testing::run_command(bin + " check " + cell, &out), 0) << out;
  EXPECT_NE(out.find("clearance kept: 10.0 mm from objects and the carried part (planner.clearance), 0.0 mm between links "
                     "(planner.collision.self_clearance)\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("closest approaches                          distance [mm]  clearance [mm]   t [s]\n"
                     "forearm / obstacle                                   10.8            10.0   1.4"),
            std::string::npos)
      << out;
  const std::regex near_miss("WARNING: near miss: forearm and obstacle come within 10\\.8 mm at t = 1\\.4\\d\\d s, less than "
                              "2\\.0 x their clearance of 10\\.0 mm \\(planner\\.clearance\\)\n");
  EXPECT_TRUE(std::regex_search(out, near_miss)) << out;
  ASSERT_EQ(testing::run_command(bin + " check --json " + cell, &out), 0) << out;
  const Json j = testing::parse_json(out, "check --json");
  EXPECT_EQ(j["clearance_margin"], 0.01);
  EXPECT_EQ(j["self_clearance"], 0.0);
  ASSERT_EQ(j["closest_approaches"].size(), 5u);
  double previous_margin = -1;
  for (const Json& a : j["closest_approaches"]) {
    const double margin = a["distance"].get<double>() - a["clearance"].get<double>();
    EXPECT_GE(margin, 0.0) << a.dump();
    EXPECT_GE(margin, previous_margin) << "least margin first";
    previous_margin = margin;
  }
  // plan.json carries the same warning in its one list.
  ASSERT_EQ(plan(cell, dir_ + "/p", "--quiet").status, 0);
  const Json p = testing::read_json(dir_ + "/p/plan.json");
  EXPECT_EQ(p["collision"]["closest_approaches"], j["closest_approaches"]);
  bool warned = false;
  for (const Json& w : p["warnings"]) warned |= w.get<std::string>().rfind("near miss: forearm and obstacle", 0) == 0;
  EXPECT_TRUE(warned) << p["warnings"].dump();
  // Less than the default is said explicitly: 1 mm gives the obstacle's near pass no warning.
  const std::string text = shipped_cell("pick_around_obstacle");
  const std::string tight = write("tight.yaml", replace(text, "planner:\n", "planner:\n  clearance: 0.001\n"));
  testing::run_command(bin + " check " + tight, &out);
  EXPECT_NE(out.find("clearance kept: 1.0 mm from objects"), std::string::npos) << out;
  // planner.collision.self_clearance and near_miss_factor are range-checked like every number.
  const std::string bad = write("bad.yaml", replace(text, "planner:\n", "planner:\n  collision: {self_clearance: -0.01}\n"));
  EXPECT_EQ(testing::run_command(bin + " check " + bad, &out), 2) << out;
  EXPECT_NE(out.find("planner.collision.self_clearance: must be between 0 and 1"), std::string::npos) << out;
  const std::string band = write("band.yaml", replace(text, "planner:\n", "planner:\n  collision: {near_miss_factor: 0.5}\n"));
  EXPECT_EQ(testing::run_command(bin + " check " + band, &out), 2) << out;
  EXPECT_NE(out.find("planner.collision.near_miss_factor: must be between 1 and 100"), std::string::npos) << out;
}

TEST_F(Cli, CheckOfAPlanFolderGivesItsVerdictWithoutPlanningAgain) {
  std::string fresh, from_plan, out;
  const std::string bin = CELLPLAN_BINARY;
  const std::string cell = write("cell.yaml", shipped_cell("pick_around_obstacle"));
  ASSERT_EQ(plan(cell, dir_ + "/p", "--quiet").status, 0);
  ASSERT_EQ(testing::run_command(bin + " check " + cell, &fresh), 0) << fresh;
  ASSERT_EQ(testing::run_command(bin + " check " + cell + " --plan " + dir_ + "/p", &from_plan), 0) << from_plan;
  // The same table, and the line that says it was not planned again.
  EXPECT_EQ(from_plan, fresh + "(the verdict of the plan in " + dir_ + "/p, written when it was planned; not re-planned)\n");
  ASSERT_EQ(testing::run_command(bin + " check --json " + cell, &fresh), 0);
  ASSERT_EQ(testing::run_command(bin + " check --json " + cell + " --plan " + dir_ + "/p", &from_plan), 0);
  Json a = testing::parse_json(fresh, "check --json"), b = testing::parse_json(from_plan, "check --json --plan");
  EXPECT_EQ(b["from_plan"], dir_ + "/p");
  EXPECT_EQ(b["cellplan_version"].get<std::string>().empty(), false);
  for (const char* k : {"from_plan", "cell_fingerprint", "cellplan_version"}) b.erase(k);
  EXPECT_EQ(a, b);
  // A not deployable plan folder: exit 1 from its document too.
  const std::string far = write("far.yaml", replace(paper_cell_text(), "{r: 0.28,  zeta: 0.40", "{r: 0.90,  zeta: 0.40"));
  plan(far, dir_ + "/far", "--quiet");
  EXPECT_EQ(testing::run_command(bin + " check " + far + " --plan " + dir_ + "/far", &out), 1) << out;
  EXPECT_NE(out.find("verdict: NOT DEPLOYABLE"), std::string::npos) << out;
  // The cell changed since it was planned: refused, nothing shown as its verdict.
  std::ofstream(cell, std::ios::app) << "# edited\n";
  EXPECT_EQ(testing::run_command(bin + " check " + cell + " --plan " + dir_ + "/p", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/p/check.json: cell_fingerprint: the plan in '" + dir_ + "/p' was made from other files than"),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("verdict"), std::string::npos) << out;
  // Another cell's folder, no folder, a seed: exit 2.
  EXPECT_EQ(testing::run_command(bin + " check " + far + " --plan " + dir_ + "/p", &out), 2) << out;
  EXPECT_EQ(testing::run_command(bin + " check " + far + " --plan " + dir_ + "/none", &out), 2) << out;
  EXPECT_NE(out.find("--plan: no check.json in"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command(bin + " check " + far + " --plan " + dir_ + "/far --seed 4", &out), 2) << out;
  EXPECT_NE(out.find("--seed: the plan in --plan's folder keeps the seed and metric it was planned with"), std::string::npos)
      << out;
  // A tampered document: refused naming the file.
  std::ofstream(dir_ + "/far/check.json") << "{\"cellplan_check\": 1";
  EXPECT_EQ(testing::run_command(bin + " check " + far + " --plan " + dir_ + "/far", &out), 2) << out;
  EXPECT_NE(out.find(dir_ + "/far/check.json: not a check document"), std::string::npos) << out;
}

TEST_F(Cli, BenchReportsStagesAndCounts) {
  std::string out;
  const std::string bin = CELLPLAN_BINARY;
  ASSERT_EQ(testing::run_command(bin + " bench " + testing::source_path("cells/paper_pick_place.yaml") + " --repeat 3 --json", &out), 0) << out;
  for (const char* key : {"\"repeat\": 3", "\"stages_ms\"", "\"elmo\"", "\"minpath\"", "\"time_scaling\"", "\"dynamics\"",
                          "\"total\"", "\"median\"", "\"configurations\": 22", "\"node_checks\": 22", "\"scene_ms\""}) {
    EXPECT_NE(out.find(key), std::string::npos) << key << "\n" << out;
  }
  // CPU time beside the wall clock: positive, and at most what the machine's cores could
  // have spent in the wall-clock time (the paper's cell plans on one thread).
  {
    const nlohmann::json j = nlohmann::json::parse(out);
    const double cpu = j.at("stages_cpu_ms").at("total").at("median").get<double>();
    const double wall = j.at("stages_ms").at("total").at("max").get<double>();
    EXPECT_GT(cpu, 0.0) << out;
    EXPECT_LE(cpu, wall * std::max(1u, std::thread::hardware_concurrency()) + 1.0) << out;
    EXPECT_EQ(j.at("stages_cpu_ms").size(), j.at("stages_ms").size());
  }
  ASSERT_EQ(testing::run_command(bin + " bench " + testing::source_path("cells/paper_pick_place.yaml") + " --repeat 2", &out), 0);
  EXPECT_NE(out.find("median ms"), std::string::npos) << out;
  EXPECT_NE(out.find("median cpu ms"), std::string::npos) << out;
  // OMPL's benchmark log for Planner Arena.
  const std::string log = dir_ + "/ompl.log";
  ASSERT_EQ(testing::run_command(bin + " bench " + testing::source_path("cells/paper_pick_place.yaml") +
                                     " --repeat 1 --quiet --ompl-log " + log + " --ompl-runs 1 --ompl-time 0.2", &out), 0) << out;
  const std::string text = read_file(log);
  EXPECT_NE(text.find("Experiment paper-pick-place"), std::string::npos);
  EXPECT_EQ(text.rfind("OMPL version 1.", 0), 0u) << text.substr(0, 40);  // not blank (Debian's OMPL_VERSION is "")
  EXPECT_NE(text.find("geometric_RRTConnect"), std::string::npos);
  EXPECT_EQ(testing::run_command(bin + " bench x.yaml --repeat 0", &out), 2);
}

TEST_F(Cli, CheckSuggestsTheAllowedPairsAsLinesToPaste) {
  std::string out;
  const std::string cell = testing::source_path("cells/kr6_pick_place.yaml");
  ASSERT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " check " + cell + " --suggest-allowed", &out), 0) << out;
  EXPECT_NE(out.find("planner:\n  collision:\n    allowed:\n"), std::string::npos) << out;
  std::istringstream lines(out);
  std::string line;
  int pairs = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("      - [", 0) != 0) continue;
    ++pairs;
    EXPECT_TRUE(line.find("# adjacent") != std::string::npos || line.find("# always in contact (sampled)") != std::string::npos ||
                line.find("# never in contact (sampled)") != std::string::npos)
        << line;
  }
  EXPECT_GT(pairs, 0) << out;
  // The same pairs as JSON, each with its reason.
  ASSERT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " check " + cell + " --suggest-allowed --json", &out), 0) << out;
  const Json j = testing::parse_json(out);
  ASSERT_TRUE(j.is_array());
  EXPECT_EQ(static_cast<int>(j.size()), pairs);
  for (const Json& p : j) EXPECT_FALSE(p.at("reason").get<std::string>().empty());
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " check " + cell + " --suggest-allowed --plan /tmp", &out), 2);
  EXPECT_NE(out.find("--suggest-allowed"), std::string::npos) << out;
}

TEST_F(Cli, UsageErrors) {
  std::string out;
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " plan", &out), 2);
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " fly cell.yaml", &out), 2);
  EXPECT_NE(out.find("unknown command"), std::string::npos);
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " plan " + testing::source_path("cells/paper_pick_place.yaml"), &out), 2);
  EXPECT_NE(out.find("--out"), std::string::npos);
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " plan x.yaml --out d --bogus", &out), 2);
  EXPECT_NE(out.find("--bogus"), std::string::npos) << out;
  // Each command has its own options and help (CLI11): another command's flag is refused
  // naming it, a missing one is named.
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " plan x.yaml --out d --samples 3", &out), 2);
  EXPECT_NE(out.find("--samples"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " export d --out f.script", &out), 2);
  EXPECT_NE(out.find("--format"), std::string::npos) << out;
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " bench x.yaml --repeat", &out), 2);
  EXPECT_NE(out.find("--repeat"), std::string::npos) << out;
  ASSERT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " plan --help", &out), 0);
  EXPECT_NE(out.find("--out"), std::string::npos) << out;
  EXPECT_EQ(out.find("--samples"), std::string::npos) << out;
  ASSERT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " workspace --help", &out), 0);
  EXPECT_NE(out.find("--samples"), std::string::npos) << out;
  ASSERT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " --help", &out), 0);
  for (const char* c : {"plan", "check", "bench", "export", "sweep", "workspace", "equations"}) EXPECT_NE(out.find(c), std::string::npos) << c;
}

TEST_F(Cli, UnreachablePointIsAnOrdinaryOutcome) {
  // P6 moved to r = 0.9, beyond the arm's reach L2 + L3 + L4 = 0.55 m.
  const std::string cell = write("far.yaml", replace(paper_cell_text(), "{r: 0.28,  zeta: 0.40", "{r: 0.90,  zeta: 0.40"));
  const std::string out = dir_ + "/far";
  const CliRun r = plan(cell, out);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("support point P6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("outside the workspace"), std::string::npos) << r.output;
  Json json = testing::read_json(out + "/plan.json");
  EXPECT_EQ(json["status"], "unreachable");
  EXPECT_EQ(json["support_points"][5]["label"], "P6");
  EXPECT_EQ(json["support_points"][5]["unreachable"]["reason"], "outside_workspace");
  // check --json writes the same record, with the same keys.
  std::string text;
  EXPECT_EQ(testing::run_command(std::string(CELLPLAN_BINARY) + " check --json " + cell, &text), 1) << text;
  Json verdict = testing::parse_json(text, "check --json");
  EXPECT_EQ(verdict["support_points"][5]["unreachable"], json["support_points"][5]["unreachable"]);

}

TEST_F(Cli, PointOutsideJointLimitsIsDiagnosedAsSuch) {
  // Behind the column (r < 0 in the arm's plane): the position is reachable by turning the
  // column, the hand orientation only with |q2| > pi/2.
  const std::string cell = write("behind.yaml", replace(paper_cell_text(), "{r: 0.28,  zeta: 0.40", "{r: -0.40,  zeta: 0.40"));
  const CliRun r = plan(cell, dir_ + "/behind");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("not with the required hand orientation"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace cellplan
