// A cycle of jobs from home and back (task.jobs, task.home): the shipped machine-tending
// cell unloads the finished part and loads a raw one. Invariants: the loop starts and ends
// in the home configuration at rest; the gripper's events are at the arrivals at the picks
// and places, with the robot still while the gripper acts; the cycle time is the motion
// plus the dwells (longer dwells lengthen it by exactly their sum and change no motion).
#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/error.h"
#include "cellplan/pipeline.h"
#include "test_support.h"

namespace cellplan {
namespace {

std::string shipped_text() {
  std::ifstream in(testing::source_path("cells/kr6_machine_tending.yaml"));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

/// The shipped cell as text (relative paths from its folder), one proposal per blocked
/// stretch to keep the test short.
Cell cycle_cell(const std::string& text) {
  return load_cell_text(testing::source_path("cells/kr6_machine_tending.yaml"),
                        replaced(text, "proposal: {planner: RRTConnect,", "proposal: {count: 1, planner: RRTConnect,"));
}

int point_index(const Plan& plan, const std::string& label) {
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    if (plan.points[k].point.label == label) return static_cast<int>(k);
  }
  return -1;
}

TEST(TaskCycle, TheLoopLeavesHomeAndComesBackTheGripperActsAtRestAndTheCycleIsTheSum) {
  const Cell cell = cycle_cell(shipped_text());
  const Eigen::VectorXd home = (Eigen::VectorXd(6) << 0, -M_PI / 2, M_PI / 2, 0, M_PI / 2, 0).finished();
  ASSERT_TRUE(cell.start.has_value());
  EXPECT_EQ(*cell.start, home);
  ASSERT_EQ(cell.support_points.front().label, "home");
  ASSERT_EQ(cell.support_points.back().label, "home-return");
  const Plan plan = plan_with_checks(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.front());
  const Trajectory& tr = plan.timing->trajectory;
  Eigen::VectorXd q, qd, qdd;
  tr.evaluate(0.0, q, qd, qdd);
  EXPECT_LT((q - home).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-9);
  tr.evaluate(tr.duration(), q, qd, qdd);
  EXPECT_LT((q - home).cwiseAbs().maxCoeff(), 1e-12) << "the loop closes in joint space";
  EXPECT_LT(qd.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_DOUBLE_EQ(plan.timing->duration, tr.duration());

  // close at each pick, open at each place, in the jobs' order, each at the arrival there
  // and with the arm still for its dwell.
  const std::vector<std::pair<std::string, GripperAction>> expected = {{"unload.pick", GripperAction::kGrasp},
                                                                        {"unload.place", GripperAction::kRelease},
                                                                        {"load.pick", GripperAction::kGrasp},
                                                                        {"load.place", GripperAction::kRelease}};
  const std::vector<TimedEvent>& events = plan.timing->events;
  ASSERT_EQ(events.size(), expected.size());
  double dwell_sum = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    EXPECT_EQ(events[i].label, expected[i].first);
    EXPECT_EQ(events[i].action, expected[i].second);
    const int k = point_index(plan, events[i].label);
    ASSERT_GE(k, 0);
    EXPECT_DOUBLE_EQ(events[i].time, plan.timing->knot_of_support_point[static_cast<std::size_t>(k)]);
    EXPECT_DOUBLE_EQ(events[i].duration, expected[i].second == GripperAction::kGrasp ? 0.3 : 0.2);
    dwell_sum += events[i].duration;
    Eigen::VectorXd q0, qa;
    tr.evaluate(events[i].time, q0, qd, qdd);
    for (int s = 1; s <= 10; ++s) {
      tr.evaluate(events[i].time + events[i].duration * s / 10.0, qa, qd, qdd);
      EXPECT_LT((qa - q0).cwiseAbs().maxCoeff(), 1e-12) << events[i].label;
    }
    if (i > 0) {
      EXPECT_GT(events[i].time, events[i - 1].time + events[i - 1].duration);
    }
  }
  // The part is in the hand from each closed gripper until it has opened.
  ASSERT_EQ(plan.timing->carrying.size(), 2u);
  EXPECT_DOUBLE_EQ(plan.timing->carrying[0].first, events[0].time + events[0].duration);
  EXPECT_DOUBLE_EQ(plan.timing->carrying[0].second, events[1].time + events[1].duration);
  EXPECT_DOUBLE_EQ(plan.timing->carrying[1].first, events[2].time + events[2].duration);
  EXPECT_DOUBLE_EQ(plan.timing->carrying[1].second, events[3].time + events[3].duration);

  // The cycle time is the motion plus the dwells: doubling the gripper's times adds
  // their sum and leaves every motion as it was.
  std::string slow = replaced(shipped_text(), "gripper: {close_time: 0.3, open_time: 0.2}", "gripper: {close_time: 0.6, open_time: 0.4}");
  const Plan slower = plan_with_checks(cycle_cell(slow));
  ASSERT_EQ(slower.status, PlanStatus::kSuccess);
  EXPECT_NEAR(slower.timing->duration - plan.timing->duration, dwell_sum, 1e-9);
  EXPECT_EQ(slower.path.sequence, plan.path.sequence);
}

TEST(TaskCycle, AJobMayBeAPointCurve) {
  // An inspection pass over the guard between the two jobs.
  const std::string text = replaced(shipped_text(), "    - name: load ",
                                    "    - name: inspect\n      points:\n"
                                    "        - {x: 0.30, y: -0.10, z: 0.65, rpy: [3.141592653589793, 0, 0]}\n"
                                    "        - {label: over, x: 0.30, y: 0.10, z: 0.65, rpy: [3.141592653589793, 0, 0]}\n"
                                    "    - name: load ");
  const Cell cell = cycle_cell(text);
  std::vector<std::string> labels;
  for (const SupportPoint& p : cell.support_points) labels.push_back(p.label);
  const auto at = std::find(labels.begin(), labels.end(), "inspect.P1");
  ASSERT_NE(at, labels.end());
  EXPECT_EQ(*(at - 1), "unload.post-place");
  EXPECT_EQ(*(at + 1), "inspect.over");
  EXPECT_EQ(*(at + 2), "load.pre-pick");
  for (const SupportPoint& p : cell.support_points) {
    if (p.label.rfind("inspect.", 0) == 0) {
      EXPECT_EQ(p.action, GripperAction::kNone);
      EXPECT_FALSE(p.carrying) << "between the unload's place and the load's pick the hand is empty";
    }
  }
  // Planned on its own (home, the pass, home): a job without a gripper action.
  const std::string base = shipped_text();
  std::string pass_only = base;
  pass_only.replace(base.find("  jobs:\n"), base.find("planner:\n") - base.find("  jobs:\n"),
                    "  jobs:\n    - name: inspect\n      points:\n"
                    "        - {x: 0.30, y: -0.10, z: 0.65, rpy: [3.141592653589793, 0, 0]}\n"
                    "        - {label: over, x: 0.30, y: 0.10, z: 0.65, rpy: [3.141592653589793, 0, 0]}\n");
  const Plan plan = plan_with_checks(cycle_cell(pass_only));
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.front());
  EXPECT_TRUE(plan.timing->events.empty());
  EXPECT_EQ(plan.points.back().point.label, "home-return");
  EXPECT_LT(point_index(plan, "inspect.P1"), point_index(plan, "inspect.over"));
  Eigen::VectorXd q, qd, qdd;
  plan.timing->trajectory.evaluate(plan.timing->duration, q, qd, qdd);
  EXPECT_LT((q - *cycle_cell(pass_only).start).cwiseAbs().maxCoeff(), 1e-12) << "back home";
}

void expect_input_error(const std::string& text, const std::string& field, const std::string& words) {
  try {
    (void)load_cell_text(testing::source_path("cells/kr6_machine_tending.yaml"), text);
    ADD_FAILURE() << "accepted: " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(TaskCycle, BadJobsAndHomesNameTheField) {
  const std::string base = shipped_text();
  expect_input_error(replaced(base, "  home: [0, -1.5707963267948966,", "  home: [4, -1.5707963267948966,"), "task.home[0]",
                     "outside its limits");
  expect_input_error(replaced(base, "  home: [0, -1.5707963267948966, 1.5707963267948966, 0, 1.5707963267948966, 0]",
                              "  home: [0, 0, 0]"),
                     "task.home", "6");
  expect_input_error(replaced(base, "  gripper:", "  start: [0, 0, 0, 0, 0, 0]\n  gripper:"), "task.start", "home or start");
  expect_input_error(replaced(base, "    - name: load ", "    - name: unload "), "task.jobs[1].name", "duplicate job name");
  expect_input_error(replaced(base, "      approach: 0.08\n      retreat: 0.08\n    - name: load",
                              "      approach: 0.08\n      retreat: 0.08\n      points: []\n    - name: load"),
                     "task.jobs[0].pick", "not both");
  expect_input_error(replaced(base, "    - name: load ", "    - name: load\n      lift: 1\n    - name: loader "), "task.jobs[1].lift",
                     "unknown");
  expect_input_error(replaced(base, "  jobs:\n", "  retreat: 0.05\n  jobs:\n"), "task.retreat", "belongs to a job");
  expect_input_error(replaced(base, "  jobs:\n", "  points: [{x: 0.3, y: 0, z: 0.6, rpy: [3.14, 0, 0]}]\n  jobs:\n"), "task",
                     "one of points");
  const std::size_t jobs = base.find("  jobs:\n");
  const std::size_t planner = base.find("planner:\n");
  std::string none = base;
  none.replace(jobs, planner - jobs, "  jobs: []\n");
  expect_input_error(none, "task.jobs", "non-empty list");
}

}  // namespace
}  // namespace cellplan
