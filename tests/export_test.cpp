// Controller programs and streams, read back by an independent reader (plain text
// parsing here, none of the exporter's code) and compared with the plan: joint targets
// in the controller's convention, segment times, tool and load data, gripper actions,
// stream samples against the continuous trajectory; and the refusals (exit 1 or 2,
// nothing written).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/controller_export.h"
#include "cellplan/error.h"
#include "cellplan/plan_output.h"
#include "cellplan/candidates.h"
#include "cellplan/planner.h"
#include "cellplan/pipeline.h"
#include "cellplan/support_curve_proposal.h"
#include "test_support.h"

namespace cellplan {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  if (pos == std::string::npos) throw std::runtime_error("no '" + from + "'");
  return s.replace(pos, from.size(), to);
}

/// A cell of the repository, with its relative paths made absolute, edited by `edit`.
std::string cell_text(const std::string& name) {
  std::string t = testing::read_file(testing::source_path("cells/" + name));
  t = std::regex_replace(t, std::regex("urdf: robots/"), "urdf: " + testing::source_path("cells/robots/"));
  t = std::regex_replace(t, std::regex("mesh: \\.\\./meshes/"), "mesh: " + testing::source_path("meshes/"));
  return t;
}

struct Planned {
  Cell cell;
  Plan plan;
  std::string dir;
};

/// Plans the cell text and writes its outputs into a fresh folder.
Planned plan_into_folder(const std::string& text) {
  Planned p;
  const std::string dir = testing::make_temp_dir();
  const std::string path = dir + "/cell.yaml";
  std::ofstream(path) << text;
  p.cell = load_cell(path);
  const CollisionScene scene(p.cell);
  CollisionChecker checker(scene);
  p.plan = plan_task(p.cell, &checker);
  p.dir = dir + "/out";
  write_plan_outputs(p.dir, p.cell, p.plan);
  return p;
}

std::vector<ExportedFile> export_from(const Planned& p, ExportFormat f, bool movej = false, double period = 0) {
  ExportOptions o;
  o.format = f;
  o.urscript_movej = movej;
  o.period = period;
  o.name = "test_program";
  ExportResult r = export_motion(read_plan_folder(p.dir), o);
  EXPECT_TRUE(r.exported()) << r.refused;
  return r.files;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<double> numbers_in(const std::string& text) {
  std::vector<double> v;
  static const std::regex number("[-+]?[0-9]*\\.?[0-9]+(?:[eE][-+]?[0-9]+)?");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), number); it != std::sregex_iterator(); ++it) v.push_back(std::stod(it->str()));
  return v;
}

Eigen::VectorXd vec(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())); }

/// The support-point configurations and arrival times of the plan.
std::vector<Eigen::VectorXd> planned_configurations(const Plan& plan) { return sequence_configurations(plan.graph, plan.path.sequence); }

/// Segment k's planned motion time: arrival at k minus the departure from k−1 (after its dwell).
double segment_time(const Plan& plan, std::size_t k) {
  const TimingResult& tm = *plan.timing;
  double start = tm.knot_of_support_point[k - 1];
  for (const TimedEvent& e : tm.events) {
    if (std::abs(e.time - start) < 1e-9 && plan.points[k - 1].point.label == e.label) start += e.duration;
  }
  return tm.knot_of_support_point[k] - start;
}

// ---------------------------------------------------------------- URScript

TEST(UrscriptExport, ServojStreamReproducesTheTrajectoryAtTheControllersPeriod) {
  const Planned p = plan_into_folder(cell_text("ur5e_pick_place.yaml"));
  ASSERT_EQ(p.plan.status, PlanStatus::kSuccess);
  const std::vector<ExportedFile> files = export_from(p, ExportFormat::kUrscript);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].extension, ".script");
  std::vector<Eigen::VectorXd> samples;
  std::vector<std::pair<std::size_t, std::string>> outputs;  // (sample index it precedes, line)
  for (const std::string& l : lines_of(files[0].content)) {
    if (l.find("  servoj([") == 0) {
      const std::string list = l.substr(l.find('[') + 1, l.find(']') - l.find('[') - 1);
      samples.push_back(vec(numbers_in(list)));
      const std::vector<double> rest = numbers_in(l.substr(l.find(']') + 1));
      ASSERT_EQ(rest.size(), 5u) << l;
      EXPECT_DOUBLE_EQ(rest[2], 0.002) << "t: the e-Series period";
    } else if (l.find("set_standard_digital_out(") != std::string::npos) {
      outputs.emplace_back(samples.size(), l);
    }
  }
  const TimingResult& tm = *p.plan.timing;
  const double T = tm.duration, h = 0.002;
  ASSERT_EQ(samples.size(), static_cast<std::size_t>(std::ceil(T / h)) + 1);
  Eigen::VectorXd q, qd, qdd;
  const Eigen::VectorXd& v_max = p.cell.planner.velocity_limits;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double t = static_cast<double>(i) * h;
    tm.trajectory.evaluate(std::min(t, T), q, qd, qdd);
    ASSERT_EQ(samples[i].size(), 6);
    EXPECT_LT((samples[i] - q).cwiseAbs().maxCoeff(), 1e-9) << "sample " << i;
    if (i > 0) {
      const Eigen::VectorXd v = (samples[i] - samples[i - 1]).cwiseAbs() / h;
      for (int a = 0; a < 6; ++a) EXPECT_LE(v[a], v_max[a] * (1 + 1e-9)) << "sample " << i << " joint " << a;
    }
  }
  // Each gripper action once, just before the first sample at or after its time.
  ASSERT_EQ(outputs.size(), 2u);
  ASSERT_EQ(tm.events.size(), 2u);
  for (std::size_t e = 0; e < 2; ++e) {
    EXPECT_NE(outputs[e].second.find(e == 0 ? "(0, True)" : "(0, False)"), std::string::npos) << outputs[e].second;
    EXPECT_EQ(outputs[e].first, static_cast<std::size_t>(std::ceil(tm.events[e].time / h - 1e-9))) << outputs[e].second;
  }
}

TEST(UrscriptExport, Cb3StreamsAt125Hz) {
  const Planned p = plan_into_folder(replace(cell_text("ur5e_pick_place.yaml"), "model: e-series", "model: cb3"));
  ASSERT_EQ(p.plan.status, PlanStatus::kSuccess);
  const std::string script = export_from(p, ExportFormat::kUrscript)[0].content;
  std::size_t n = 0;
  for (const std::string& l : lines_of(script)) n += l.find("  servoj([") == 0 && l.find(", 0.008, 0.1, 300)") != std::string::npos;
  EXPECT_EQ(n, static_cast<std::size_t>(std::ceil(p.plan.timing->duration / 0.008)) + 1);
}

TEST(UrscriptExport, MovejProgramHasEveryTargetItsSegmentTimeAndTheDwells) {
  const Planned p = plan_into_folder(cell_text("ur5e_pick_place.yaml"));
  ASSERT_EQ(p.plan.status, PlanStatus::kSuccess);
  const std::string script = export_from(p, ExportFormat::kUrscript, true)[0].content;
  std::vector<Eigen::VectorXd> targets;
  std::vector<double> times, blends, sleeps;
  std::vector<std::string> order;  // movej / out / sleep, as they come
  for (const std::string& l : lines_of(script)) {
    if (l.find("  movej([") == 0) {
      const std::string list = l.substr(l.find('[') + 1, l.find(']') - l.find('[') - 1);
      targets.push_back(vec(numbers_in(list)));
      const auto t = l.find("t="), r = l.find("r=");
      if (t != std::string::npos) {
        times.push_back(std::stod(l.substr(t + 2)));
        blends.push_back(std::stod(l.substr(r + 2)));
      }
      order.push_back("move");
    } else if (l.find("set_standard_digital_out") != std::string::npos) {
      order.push_back(l.find("True") != std::string::npos ? "close" : "open");
    } else if (l.find("  sleep(") == 0) {
      sleeps.push_back(std::stod(l.substr(8)));
    }
  }
  const std::vector<Eigen::VectorXd> qs = planned_configurations(p.plan);
  ASSERT_EQ(targets.size(), qs.size());
  for (std::size_t k = 0; k < qs.size(); ++k) EXPECT_LT((targets[k] - qs[k]).cwiseAbs().maxCoeff(), 1e-12) << k;
  ASSERT_EQ(times.size(), qs.size() - 1);
  double total = 0;
  for (std::size_t k = 1; k < qs.size(); ++k) {
    EXPECT_NEAR(times[k - 1], segment_time(p.plan, k), 1e-12) << k;
    total += times[k - 1];
    EXPECT_LE(blends[k - 1], p.cell.planner.max_deviation + 1e-12);
  }
  EXPECT_EQ(blends.back(), 0.0) << "the place is a stop";
  ASSERT_EQ(sleeps.size(), 2u);
  EXPECT_DOUBLE_EQ(sleeps[0], 0.3);
  EXPECT_DOUBLE_EQ(sleeps[1], 0.2);
  EXPECT_NEAR(total + sleeps[0] + sleeps[1], p.plan.timing->duration, 1e-9) << "segments and dwells make the cycle";
  // close right after reaching the pick (the first target), open after the last move
  ASSERT_GE(order.size(), 3u);
  EXPECT_EQ(order[1], "close");
  EXPECT_EQ(order.back(), "open");
  EXPECT_EQ(std::count(order.begin(), order.end(), "close"), 1);
  EXPECT_EQ(std::count(order.begin(), order.end(), "open"), 1);
}

// ---------------------------------------------------------------- ABB RAPID

struct RapidProgram {
  std::map<std::string, Eigen::VectorXd> targets;  // name -> degrees
  std::vector<std::string> moves;                  // target names in order
  std::vector<double> move_times;                  // \T of the timed moves
  std::vector<std::string> zones;
  std::vector<std::pair<std::string, double>> actions;  // SetDO value / WaitTime
  std::vector<std::string> grip_loads;
  std::vector<double> tooldata, loaddata;
};

RapidProgram read_rapid(const std::string& text) {
  RapidProgram r;
  static const std::regex target("CONST jointtarget (\\w+) := \\[\\[([^\\]]*)\\]");
  static const std::regex move("MoveAbsJ (\\w+)\\\\NoEOffs, v\\d+(?:\\\\T:=([0-9.]+))?, (\\w+), (\\w+);");
  std::string pending_do;
  for (const std::string& l : lines_of(text)) {
    std::smatch m;
    if (std::regex_search(l, m, target)) {
      r.targets[m[1]] = vec(numbers_in(m[2]));
    } else if (std::regex_search(l, m, move)) {
      r.moves.push_back(m[1]);
      if (m[2].matched) r.move_times.push_back(std::stod(m[2]));
      r.zones.push_back(m[3]);
    } else if (l.find("SetDO ") != std::string::npos) {
      r.actions.emplace_back(l.find(", 1;") != std::string::npos ? "close" : "open", 0.0);
    } else if (l.find("WaitTime ") != std::string::npos) {
      r.actions.back().second = std::stod(l.substr(l.find("WaitTime ") + 9));
    } else if (l.find("GripLoad ") != std::string::npos) {
      r.grip_loads.push_back(l.substr(l.find("GripLoad ") + 9, l.find(';') - l.find("GripLoad ") - 9));
    } else if (l.find("PERS tooldata") != std::string::npos) {
      r.tooldata = numbers_in(l.substr(l.find(":=")));
    } else if (l.find("PERS loaddata") != std::string::npos) {
      r.loaddata = numbers_in(l.substr(l.find(":=")));
    }
  }
  return r;
}

void expect_rapid_matches_plan(const Planned& p, const RapidProgram& r) {
  const std::vector<Eigen::VectorXd> qs = planned_configurations(p.plan);
  ASSERT_EQ(r.targets.size(), qs.size()) << "one target per support point";
  ASSERT_EQ(r.moves.size(), qs.size());
  const ControllerConvention& c = *p.cell.controller;
  for (std::size_t k = 0; k < qs.size(); ++k) {
    Eigen::VectorXd deg = r.targets.at(r.moves[k]);
    ASSERT_EQ(deg.size(), 6);
    Eigen::VectorXd q = deg * kDeg;
    if (c.j23_coupled) q[2] -= q[1];  // the reader's own inverse of the linkage convention
    q = (q - c.offsets).cwiseQuotient(c.signs);
    EXPECT_LT((q - qs[k]).cwiseAbs().maxCoeff(), 1e-6) << "support point " << k;
  }
  ASSERT_EQ(r.move_times.size(), qs.size() - 1);
  for (std::size_t k = 1; k < qs.size(); ++k) EXPECT_NEAR(r.move_times[k - 1], segment_time(p.plan, k), 5.1e-5) << k;
  EXPECT_EQ(r.zones.back(), "fine");
}

TEST(RapidExport, Irb2400TargetsTimesToolLoadAndGripper) {
  const Planned p = plan_into_folder(cell_text("irb2400_pick_place.yaml"));
  ASSERT_EQ(p.plan.status, PlanStatus::kSuccess);
  const RapidProgram r = read_rapid(export_from(p, ExportFormat::kRapid)[0].content);
  expect_rapid_matches_plan(p, r);
  // tooldata [robhold, [[x, y, z], [q1..q4]], [mass, [cog], [aom], ix, iy, iz]] = the cell's tool
  const ToolDescription& tool = *p.cell.tool;
  ASSERT_EQ(r.tooldata.size(), 18u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.tooldata[static_cast<std::size_t>(i)], 1000 * tool.X_FT.translation()[i], 1e-3);
  EXPECT_NEAR(r.tooldata[3], 1.0, 1e-9);  // no rotation of the TCP
  EXPECT_NEAR(r.tooldata[7], tool.inertial.mass, 1e-4);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.tooldata[8 + static_cast<std::size_t>(i)], 1000 * tool.inertial.p_LCom[i], 1e-3);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.tooldata[15 + static_cast<std::size_t>(i)], tool.inertial.I_Com_L(i, i), 1e-6);
  ASSERT_EQ(r.loaddata.size(), 11u);
  EXPECT_NEAR(r.loaddata[0], p.cell.part->mass, 1e-4);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.loaddata[1 + static_cast<std::size_t>(i)], 1000 * p.cell.part->p_LCom[i], 1e-3);
  // the gripper: close at the pick, open at the place, each once, with the dwell
  ASSERT_EQ(r.actions.size(), 2u);
  EXPECT_EQ(r.actions[0].first, "close");
  EXPECT_DOUBLE_EQ(r.actions[0].second, 0.25);
  EXPECT_EQ(r.actions[1].first, "open");
  EXPECT_DOUBLE_EQ(r.actions[1].second, 0.2);
  EXPECT_EQ(r.grip_loads, (std::vector<std::string>{"l_part", "load0"}));
}

TEST(RapidExport, CoupledAxesAddAxisTwoToAxisThree) {
  const Planned p = plan_into_folder(
      replace(cell_text("irb2400_pick_place.yaml"), "gripper_output: doGripper}", "gripper_output: doGripper, j23_coupled: true}"));
  ASSERT_EQ(p.plan.status, PlanStatus::kSuccess);
  ASSERT_TRUE(p.cell.controller->j23_coupled);
  const RapidProgram r = read_rapid(export_from(p, ExportFormat::kRapid)[0].content);
  expect_rapid_matches_plan(p, r);
  const Eigen::VectorXd q0 = planned_configurations(p.plan)[0];
  EXPECT_NEAR(r.targets.at(r.moves[0])[2], (q0[1] + q0[2]) / kDeg, 1e-5);
}

// ---------------------------------------------------------------- KUKA KRL

/// A KR 6 pick and place with a tool, a gripper and a part; `controller` is the robot's.
std::string kr6_gripper_cell(const std::string& controller) {
  return "cellplan: 1\nrobot:\n  urdf: " + testing::source_path("cells/robots/kuka_kr6_r700_sixx.urdf") +
         "\n  ik: {solver: opw}\n  controller: " + controller +
         "\ntool:\n  name: gripper\n  flange: tool0\n  tcp: {xyz: [0, 0, 0.1], rpy: [0, 0, 0.3]}\n  mass: 1.2\n  com: [0, 0, 0.04]\n"
         "task:\n  coordinates: cartesian\n  orientation: rpy\n"
         "  pick: {x: 0.45, y: -0.2, z: 0.25, rpy: [3.141592653589793, 0, 0]}\n"
         "  place: {x: 0.45, y: 0.2, z: 0.3, rpy: [3.141592653589793, 0, 0.5]}\n  approach: 0.05\n  retreat: 0.05\n"
         "  gripper: {close_time: 0.3, open_time: 0.2}\n  part: {mass: 2.0, com: [0, 0, 0.03]}\n"
         "planner:\n  acceleration_limits: [8, 8, 10, 15, 15, 20]\n  max_deviation: 0.01\n";
}

struct KrlProgram {
  std::map<std::string, Eigen::VectorXd> targets;  // XPn -> A1..A6 (deg)
  std::vector<std::string> moves;
  std::vector<double> planned_times;  // from the comments
  std::vector<std::pair<std::string, double>> actions;
  std::vector<std::vector<double>> loads;
  std::vector<double> tool;
};

KrlProgram read_krl(const std::string& src, const std::string& dat) {
  KrlProgram k;
  static const std::regex e6("DECL E6AXIS (XP\\d+)=\\{A1 ([-0-9.]+),A2 ([-0-9.]+),A3 ([-0-9.]+),A4 ([-0-9.]+),A5 ([-0-9.]+),A6 ([-0-9.]+),");
  for (const std::string& l : lines_of(dat)) {
    std::smatch m;
    if (std::regex_search(l, m, e6)) {
      Eigen::VectorXd a(6);
      for (int i = 0; i < 6; ++i) a[i] = std::stod(m[2 + i]);
      k.targets[m[1]] = a;
    }
  }
  static const std::regex sptp("^SPTP (XP\\d+)");
  for (const std::string& l : lines_of(src)) {
    std::smatch m;
    if (std::regex_search(l, m, sptp)) {
      k.moves.push_back(m[1]);
      const auto c = l.find("planned ");
      if (c != std::string::npos) k.planned_times.push_back(std::stod(l.substr(c + 8)));
    } else if (l.find("$OUT[") == 0) {
      k.actions.emplace_back(l.find("= TRUE") != std::string::npos ? "close" : "open", 0.0);
    } else if (l.find("WAIT SEC ") == 0) {
      k.actions.back().second = std::stod(l.substr(9));
    } else if (l.find("$LOAD = ") == 0) {
      k.loads.push_back(numbers_in(l.substr(8)));
    } else if (l.find("$TOOL = ") == 0) {
      k.tool = numbers_in(l.substr(8));
    }
  }
  return k;
}

TEST(KrlExport, Kr6TargetsInTheControllersConventionToolLoadAndGripper) {
  for (const std::string& controller :
       {std::string("{vendor: kuka}"),
        std::string("{vendor: kuka, signs: [1, -1, 1, -1, 1, 1], offsets: [0, 1.5707963267948966, -0.5, 0, 0, 0.25], gripper_output: 7}")}) {
    SCOPED_TRACE(controller);
    const Planned p = plan_into_folder(kr6_gripper_cell(controller));
    ASSERT_EQ(p.plan.status, PlanStatus::kSuccess);
    const std::vector<ExportedFile> files = export_from(p, ExportFormat::kKrl);
    ASSERT_EQ(files.size(), 2u);
    EXPECT_EQ(files[0].extension, ".src");
    EXPECT_EQ(files[1].extension, ".dat");
    EXPECT_NE(files[0].content.find("DEF test_program( )"), std::string::npos);
    EXPECT_NE(files[1].content.find("DEFDAT test_program PUBLIC"), std::string::npos);
    const KrlProgram k = read_krl(files[0].content, files[1].content);
    const std::vector<Eigen::VectorXd> qs = planned_configurations(p.plan);
    const ControllerConvention& c = *p.cell.controller;
    ASSERT_EQ(k.targets.size(), qs.size());
    ASSERT_EQ(k.moves.size(), qs.size());
    for (std::size_t i = 0; i < qs.size(); ++i) {
      EXPECT_EQ(k.moves[i], "XP" + std::to_string(i + 1)) << "in order, each once";
      const Eigen::VectorXd q = (k.targets.at(k.moves[i]) * kDeg - c.offsets).cwiseQuotient(c.signs);
      EXPECT_LT((q - qs[i]).cwiseAbs().maxCoeff(), 1e-6) << i;
    }
    ASSERT_EQ(k.planned_times.size(), qs.size() - 1);
    for (std::size_t i = 1; i < qs.size(); ++i) EXPECT_NEAR(k.planned_times[i - 1], segment_time(p.plan, i), 5.1e-5);
    // $TOOL {X, Y, Z (mm), A, B, C (deg, Z-Y-X)} = the cell's TCP
    ASSERT_EQ(k.tool.size(), 6u);
    EXPECT_NEAR(k.tool[2], 100.0, 1e-3);
    EXPECT_NEAR(k.tool[3], 0.3 / kDeg, 1e-4);
    // $LOAD: the tool, then tool and part while carried, then the tool again
    ASSERT_EQ(k.loads.size(), 3u);
    EXPECT_NEAR(k.loads[0][0], 1.2, 1e-4);
    EXPECT_NEAR(k.loads[1][0], 3.2, 1e-4);
    EXPECT_NEAR(k.loads[1][3], 1000 * (1.2 * 0.04 + 2.0 * (0.1 + 0.03)) / 3.2, 1e-3) << "combined centre of mass, flange z";
    EXPECT_NEAR(k.loads[2][0], 1.2, 1e-4);
    ASSERT_EQ(k.actions.size(), 2u);
    EXPECT_EQ(k.actions[0], (std::pair<std::string, double>{"close", 0.3}));
    EXPECT_EQ(k.actions[1], (std::pair<std::string, double>{"open", 0.2}));
    EXPECT_NE(files[0].content.find("$OUT[" + c.gripper_output + "] = TRUE"), std::string::npos);
  }
}

// ---------------------------------------------------------------- csv streams

TEST(CsvExport, RsiStreamInDegreesAtFourMillisecondsWithTheGripperState) {
  const Planned p = plan_into_folder(kr6_gripper_cell("{vendor: kuka}"));
  ASSERT_EQ(p.plan.status, PlanStatus::kSuccess);
  for (double period : {0.0, 0.012}) {
    const std::vector<std::string> rows = lines_of(export_from(p, ExportFormat::kCsv, false, period)[0].content);
    const double h = period > 0 ? period : 0.004;
    const TimingResult& tm = *p.plan.timing;
    ASSERT_EQ(rows.size(), static_cast<std::size_t>(std::ceil(tm.duration / h)) + 2);  // + header
    EXPECT_EQ(rows[0], "t,A1_deg,A2_deg,A3_deg,A4_deg,A5_deg,A6_deg,gripper");
    Eigen::VectorXd q, qd, qdd;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const std::vector<double> v = numbers_in(rows[i]);
      ASSERT_EQ(v.size(), 8u);
      EXPECT_NEAR(v[0], static_cast<double>(i - 1) * h, 1e-12);
      tm.trajectory.evaluate(std::min(v[0], tm.duration), q, qd, qdd);
      EXPECT_LT((vec(std::vector<double>(v.begin() + 1, v.begin() + 7)) * kDeg - q).cwiseAbs().maxCoeff(), 1e-9) << i;
      const bool closed = v[0] >= tm.events[0].time - 1e-12 && v[0] < tm.events[1].time - 1e-12;
      EXPECT_EQ(v[7], closed ? 1.0 : 0.0) << "t = " << v[0];
    }
  }
}

// ---------------------------------------------------------------- refusals

/// KRL of the motion: refused (an ordinary outcome, no files), saying `words`.
void expect_refused(const PlannedMotion& m, const std::string& words) {
  ExportOptions o;
  o.format = ExportFormat::kKrl;
  o.name = "test_program";
  const ExportResult r = export_motion(m, o);
  EXPECT_FALSE(r.exported());
  EXPECT_TRUE(r.files.empty());
  EXPECT_NE(r.refused.find(words), std::string::npos) << r.refused;
}

TEST(ExportRefusals, AFailedPlanANonFittingFormatAndABrokenLimit) {
  // A plan that failed: no motion to export (exit 1).
  {
    const std::string text = replace(kr6_gripper_cell("{vendor: kuka}"), "z: 0.25,", "z: 1.5,");  // out of reach
    const Planned p = plan_into_folder(text);
    ASSERT_NE(p.plan.status, PlanStatus::kSuccess);
    const PlannedMotion failed = read_plan_folder(p.dir);
    EXPECT_EQ(failed.status, to_string(p.plan.status));
    expect_refused(failed, "did not succeed (status " + std::string(to_string(p.plan.status)) + ")");
  }
  const Planned p = plan_into_folder(kr6_gripper_cell("{vendor: kuka}"));
  ASSERT_EQ(p.plan.status, PlanStatus::kSuccess);
  // The format of another maker's controller: bad input naming --format.
  try {
    (void)export_from(p, ExportFormat::kRapid);
    ADD_FAILURE() << "RAPID for a KUKA";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "--format");
  }
  // A robot with no known convention.
  PlannedMotion m = read_plan_folder(p.dir);
  m.controller.reset();
  try {
    ExportOptions o;
    o.format = ExportFormat::kCsv;
    (void)export_motion(m, o);
    ADD_FAILURE() << "no convention";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robot.controller");
  }
  // Limits checked again before writing: a target outside them, a stream too fast.
  m = read_plan_folder(p.dir);
  m.upper[1] = m.points[2].q[1] - 0.01;
  expect_refused(m, "is outside its limits");
  ExportOptions o;
  o.name = "test_program";
  m = read_plan_folder(p.dir);
  m.velocity_limits *= 0.5;
  o.format = ExportFormat::kCsv;
  const ExportResult fast = export_motion(m, o);
  EXPECT_FALSE(fast.exported());
  EXPECT_NE(fast.refused.find("above its limit"), std::string::npos) << fast.refused;
}

// ---------------------------------------------------------------- the command line

struct CliRun {
  int status;
  std::string output;
};
CliRun cli(const std::string& args) {
  CliRun r;
  r.status = testing::run_command(std::string(CELLPLAN_BINARY) + " " + args, &r.output);
  return r;
}

TEST(ExportCli, ExitStatusesAndNothingWrittenOnRefusal) {
  const std::string dir = testing::make_temp_dir();
  const std::string cell = dir + "/cell.yaml";
  std::ofstream(cell) << kr6_gripper_cell("{vendor: kuka}");
  // plan --export writes the program into the plan folder, the same as export from it.
  const CliRun planned = cli("plan '" + cell + "' --out '" + dir + "/out' --export krl --quiet");
  ASSERT_EQ(planned.status, 0) << planned.output;
  const std::string program = dir + "/out/cell";  // named after the cell (here: its file's name)
  ASSERT_TRUE(fs::exists(program + ".src") && fs::exists(program + ".dat"));
  const CliRun exported = cli("export '" + dir + "/out' --format krl --out '" + dir + "/cell.src' --quiet");
  ASSERT_EQ(exported.status, 0) << exported.output;
  EXPECT_EQ(testing::read_file(dir + "/cell.src"), testing::read_file(program + ".src"));
  EXPECT_EQ(testing::read_file(dir + "/cell.dat"), testing::read_file(program + ".dat"));

  // KRL names the program after its file; --out a folder; the wrong maker: exit 2, nothing written.
  for (const std::string& bad : {std::string("--format krl --out '" + dir + "/Bad-Name.src'"),
                                 std::string("--format krl --out '" + dir + "/x.krl'"), std::string("--format rapid --out '" + dir + "/x.mod'"),
                                 std::string("--format csv --out '" + dir + "'"), std::string("--format gcode --out '" + dir + "/x'")}) {
    const CliRun r = cli("export '" + dir + "/out' " + bad);
    EXPECT_EQ(r.status, 2) << bad << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(dir + "/x.mod"));
  EXPECT_FALSE(fs::exists(dir + "/x.krl"));

  // A failed plan: exit 1 from export, and nothing written.
  std::ofstream(cell) << replace(kr6_gripper_cell("{vendor: kuka}"), "z: 0.25,", "z: 1.5,");
  EXPECT_EQ(cli("plan '" + cell + "' --out '" + dir + "/failed' --quiet").status, 1);
  const CliRun refused = cli("export '" + dir + "/failed' --format csv --out '" + dir + "/failed.csv'");
  EXPECT_EQ(refused.status, 1) << refused.output;
  EXPECT_NE(refused.output.find("did not succeed"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir + "/failed.csv"));

  // A robot with no convention refuses before planning: exit 2 naming the cell file and field.
  const std::string paper = dir + "/paper.yaml";
  std::ofstream(paper) << testing::paper_cell_text();
  const CliRun unknown = cli("plan '" + paper + "' --out '" + dir + "/paper' --export csv");
  EXPECT_EQ(unknown.status, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("paper.yaml: robot.controller"), std::string::npos) << unknown.output;
  EXPECT_FALSE(fs::exists(dir + "/paper"));

  // A malformed plan.json: exit 2 naming the file and the line.
  std::ofstream(dir + "/out/plan.json") << "{\n  \"cellplan\": 1,\n  \"status\": \n}";
  const CliRun malformed = cli("export '" + dir + "/out' --format csv --out '" + dir + "/m.csv'");
  EXPECT_EQ(malformed.status, 2) << malformed.output;
  EXPECT_NE(malformed.output.find("plan.json:4"), std::string::npos) << malformed.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cellplan
