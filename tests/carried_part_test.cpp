// The carried part (task.part with geometry): in the hand from the pick to the place, it
// is checked against the cell and the arm, not against the gripper that holds it, and it
// may touch its support only on the motions leaving the pick and reaching the place.
// Invariants: a cell where only the part (not the arm) hits an obstacle is blocked on the
// given curve and planned around the obstacle with a proposal; the delivered motion,
// sampled densely, keeps the part free.
#include <algorithm>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/error.h"
#include "cellplan/holding.h"
#include "cellplan/planner.h"
#include "cellplan/pipeline.h"
#include "cellplan/support_curve_proposal.h"
#include "test_support.h"

namespace cellplan {
namespace {

/// The paper's arm, tray and obstacle; the paper's curve reduced to pick, two via points
/// beside the obstacle and the place. The arm passes the obstacle 8 cm inside its inner
/// face (r = 0.28 against 0.36); a bar held along the hand's −x axis (radially outward
/// while the hand points down) reaches 0.13 m further and hits it.
std::string paper_cell(const std::string& part) {
  return "cellplan: 1\nname: carried-part\nrobot:\n  urdf: " + testing::source_path("cells/robots/paper_arm.urdf") +
         "\n  tool_link: tip\nobjects:\n"
         "  - {name: tray, mesh: " + testing::source_path("meshes/tray.stl") +
         ", pose: {xyz: [0.2, 0.34641016151377546, 0.10], rpy: [0, 0, 1.0471975511965976]}}\n"
         "  - {name: obstacle, mesh: " + testing::source_path("meshes/obstacle.stl") + ", pose: {xyz: [0.0, 0.42, 0.0]}}\n"
         "task:\n  coordinates: cylindrical\n  orientation: hand_angle\n"
         "  pick:  {r: 0.40, zeta: 0.15, theta: 1.0471975511965976, chi: 0}\n"
         "  via:\n"
         "    - {r: 0.28, zeta: 0.20, theta: 1.0471975511965976, chi: 0}\n"
         "    - {r: 0.28, zeta: 0.55, theta: 2.0943951023931957, chi: 0}\n"
         "    - {r: 0.315, zeta: 0.55, theta: 2.0943951023931957, chi: 0.7853981633974483}\n"
         "  place: {r: 0.40, zeta: 0.55, theta: 2.0943951023931957, chi: 1.5707963267948966}\n"
         "  retreat: {pick: 0.05}\n  approach: {place: 0.05}\n"
         "  start: [1.0472, -0.8321, 3.8322, 1.7121]\n" +
         part +
         "planner:\n  velocity_limits: [1, 1, 1, 1]\n  acceleration_limits: [2, 2, 2, 2]\n  seed: 1\n"
         "  max_deviation: 0.02\n";
}

const char* kBar = "  part:\n    mass: 0.2\n    geometry:\n      - box: [0.14, 0.03, 0.03]\n        pose: {xyz: [-0.06, 0, 0]}\n";
/// A block hanging 5 cm below the hand: at the pick it stands in the tray, its foot 1 cm
/// into the tray's floor (the part lying in its pocket).
const char* kBlock = "  part:\n    mass: 0.2\n    geometry:\n      - box: [0.03, 0.03, 0.05]\n        pose: {xyz: [0, 0, 0.025]}\n";

Cell load_text(const std::string& name, const std::string& text) {
  static const std::string dir = testing::make_temp_dir();
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return load_cell(path);
}

int point_index(const Plan& plan, const std::string& label) {
  for (std::size_t k = 0; k < plan.points.size(); ++k) {
    if (plan.points[k].point.label == label) return static_cast<int>(k);
  }
  return -1;
}

Eigen::VectorXd planned(const Plan& plan, int k) {
  return Eigen::Map<const Eigen::VectorXd>(plan.graph.config(k, plan.path.sequence[static_cast<std::size_t>(k)]), plan.graph.dof);
}

/// The first instant of the delivered motion between the post-pick and the pre-place
/// (4000 samples) at which the held part collides, or a negative number.
double first_part_collision(const Plan& plan, CollisionChecker& checker) {
  const double t0 = plan.timing->knot_of_support_point[static_cast<std::size_t>(point_index(plan, "post-pick"))];
  const double t1 = plan.timing->knot_of_support_point[static_cast<std::size_t>(point_index(plan, "pre-place"))];
  Holding held;
  held.part = true;
  Eigen::VectorXd q, qd, qdd;
  for (int i = 0; i <= 4000; ++i) {
    const double t = t0 + (t1 - t0) * i / 4000.0;
    plan.timing->trajectory.evaluate(t, q, qd, qdd);
    if (checker.check_configuration(q, held).collision) return t;
  }
  return -1;
}

TEST(CarriedPart, OnlyThePartHitsTheObstacleTheGivenCurveIsBlockedAndAProposalGoesAround) {
  const Cell arm_only = load_text("arm_only.yaml", paper_cell(""));
  const Cell with_bar = load_text("bar.yaml", paper_cell(kBar));
  ASSERT_EQ(with_bar.part_geometry.size(), 1u);
  const CollisionScene scene(with_bar);
  ASSERT_GT(scene.num_part_pairs(), 2);  // tray, obstacle and the arm's links
  const auto& allowed = scene.allowed_pairs();
  EXPECT_TRUE(std::any_of(allowed.begin(), allowed.end(), [](const AllowedPair& p) {
    return p.b == "part" && p.reason == "holds the part";
  })) << "the gripper that holds the part is not checked against it";

  // The given curve (no proposals, no inserted points): free for the arm alone, blocked
  // by the part.
  Cell straight_arm = arm_only, straight_bar = with_bar;
  for (Cell* c : {&straight_arm, &straight_bar}) {
    c->planner.max_insertions = 0;
    c->planner.max_deviation = c->planner.max_orientation_deviation = std::numeric_limits<double>::infinity();
  }
  CollisionChecker checker(scene);
  const Plan arm_plan = plan_cell(straight_arm, &checker);
  ASSERT_EQ(arm_plan.status, PlanStatus::kSuccess) << (arm_plan.diagnosis.empty() ? "" : arm_plan.diagnosis.front());
  EXPECT_GT(first_part_collision(arm_plan, checker), 0) << "the arm's own motion carries the bar through the obstacle";
  const Plan blocked = plan_cell(straight_bar, &checker);
  EXPECT_EQ(blocked.status, PlanStatus::kNoSequence);
  const auto& edges = blocked.collision.blocked_edges;
  const bool part_hits = std::any_of(edges.begin(), edges.end(), [](const BlockedEdge& e) {
    return (e.contact.body_a == "part" && e.contact.body_b == "obstacle") ||
           (e.contact.body_b == "part" && e.contact.body_a == "obstacle");
  });
  EXPECT_TRUE(part_hits) << "blocked by the part against the obstacle";

  // With the proposals: planned, around the obstacle, and free when sampled densely.
  const Plan plan = plan_task(with_bar, &checker);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.front());
  EXPECT_TRUE(std::any_of(plan.stretches.begin(), plan.stretches.end(), [](const StretchReport& s) { return s.proposed; }));
  EXPECT_LT(first_part_collision(plan, checker), 0);
  // The straight plan of the arm alone was faster: the detour costs time.
  const Plan arm_task = plan_task(arm_only, &checker);
  ASSERT_EQ(arm_task.status, PlanStatus::kSuccess);
  EXPECT_GT(plan.timing->duration, arm_task.timing->duration);
}

TEST(CarriedPart, ItMayTouchItsSupportOnlyOnTheMotionLeavingThePick) {
  const Cell cell = load_text("block.yaml", paper_cell(kBlock));
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const Plan plan = plan_task(cell, &checker);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.front());
  const int pick = point_index(plan, "pick"), post = point_index(plan, "post-pick");
  ASSERT_EQ(post, pick + 1);
  const Eigen::VectorXd qa = planned(plan, pick), qb = planned(plan, post);
  EXPECT_EQ(checker.part_contacts(qa), std::vector<std::string>{"tray"});
  EXPECT_TRUE(checker.part_contacts(qb).empty()) << "lifted 5 cm, the block is out of the tray";
  // The motion out of the pocket is blocked if the tray may not touch the part, free if
  // it may (its support), and the rest of the way the tray counts again.
  Holding held;
  held.part = true;
  const MotionReport strict = checker.check_motion(qa, qb, held);
  EXPECT_FALSE(strict.feasible);
  EXPECT_EQ(strict.contact.body_a == "tray" ? strict.contact.body_b : strict.contact.body_a, "part");
  const Holding leaving = motion_holding(checker, plan.points[static_cast<std::size_t>(pick)].point, qa,
                                         plan.points[static_cast<std::size_t>(post)].point, qb);
  EXPECT_TRUE(leaving.part);
  EXPECT_EQ(leaving.may_touch, std::vector<std::string>{"tray"});
  EXPECT_TRUE(checker.check_motion(qa, qb, leaving).feasible);
  const Holding onwards = motion_holding(checker, plan.points[static_cast<std::size_t>(post)].point, qb,
                                         plan.points[static_cast<std::size_t>(post + 1)].point, planned(plan, post + 1));
  EXPECT_TRUE(onwards.part);
  EXPECT_TRUE(onwards.may_touch.empty());
  // At the pick and the place the part rests on its support: those configurations are
  // checked without it; every point between carries it; after the place it is gone.
  const int place = point_index(plan, "place");
  for (int k = 0; k < static_cast<int>(plan.points.size()); ++k) {
    const SupportPoint& p = plan.points[static_cast<std::size_t>(k)].point;
    EXPECT_EQ(node_holding(p).part, k > pick && k < place) << p.label;
    EXPECT_EQ(p.carrying, k >= pick && k < place) << p.label;
  }
  EXPECT_LT(first_part_collision(plan, checker), 0);
}

void expect_input_error(const std::string& text, const std::string& field, const std::string& words) {
  try {
    (void)load_text("bad.yaml", text);
    ADD_FAILURE() << "accepted: " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(CarriedPart, BadGeometryNamesTheField) {
  expect_input_error(paper_cell("  part:\n    mass: 1\n    geometry: []\n"), "task.part.geometry", "non-empty list");
  expect_input_error(paper_cell("  part:\n    mass: 1\n    geometry:\n      - {box: [0.1, 0, 0.1]}\n"),
                     "task.part.geometry[0].box[1]", "");
  expect_input_error(paper_cell("  part:\n    mass: 1\n    geometry:\n      - {box: [0.1, 0.1, 0.1], colour: red}\n"),
                     "task.part.geometry[0].colour", "unknown");
  expect_input_error(paper_cell("  part:\n    mass: 1\n    name: obstacle\n"), "task.part.name", "already named");
  expect_input_error(paper_cell("  part:\n    mass: 1\n    name: tip\n"), "task.part.name", "link named");
}

}  // namespace
}  // namespace cellplan
