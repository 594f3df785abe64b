// Collision-aware planning of cells: the paper's cell, infeasible tasks and their
// diagnosis, lazy against eager edge checking, support-point insertion.
#include <cmath>

#include <optional>

#include <gtest/gtest.h>

#include "cellplan/elmo.h"

#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/forward_kinematics.h"
#include "cellplan/motion_check.h"
#include "cellplan/random.h"
#include "test_support.h"

namespace cellplan {
namespace {

Plan plan_with_collision(const Cell& cell) {
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  return plan_cell(cell, &checker);
}

/// The paper's cell restricted to the support points with these labels.
Cell paper_subset(const std::vector<std::string>& labels) {
  Cell cell = testing::paper_cell();
  std::vector<TaskPoint> pts;
  for (const SupportPoint& p : cell.support_points) {
    for (const std::string& l : labels) {
      if (p.label == l) {
        TaskPoint t = p.point;
        t.label = l;
        pts.push_back(t);
      }
    }
  }
  cell.support_points = make_support_points(cell.coordinates, cell.orientation, pts);
  return cell;
}

TEST(CollisionPlanning, PaperCellIsFeasibleAndCollisionFreeAtFineResolution) {
  const Cell& cell = testing::paper_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const Plan plan = plan_cell(cell, &checker);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  EXPECT_EQ(plan.path.sequence, std::vector<int>(11, 0));
  EXPECT_EQ(plan.insertions, 0);
  EXPECT_EQ(plan.collision.infeasible_nodes, 0);
  EXPECT_EQ(plan.collision.node_checks, 22);
  // Lazy: MINPATH's path needed its 10 edges; far fewer than all 40 plus candidates.
  EXPECT_LT(plan.collision.edge_checks, plan.collision.edges_in_graph);
  // Dense sampling of the delivered motion: never in contact; the reported minimum
  // (over the output samples) is not below the dense one.
  const Trajectory& tr = plan.timing->trajectory;
  Eigen::VectorXd q, qd, qdd;
  double dense_min = HUGE_VAL;
  for (int i = 0; i <= 5000; ++i) {
    tr.evaluate(tr.duration() * i / 5000, q, qd, qdd);
    const ContactReport c = checker.proximity(q);
    EXPECT_FALSE(c.collision) << "t = " << tr.duration() * i / 5000;
    dense_min = std::min(dense_min, c.distance);
  }
  EXPECT_GT(dense_min, 0.01);
  EXPECT_LE(dense_min, plan.collision.min_clearance.distance + 1e-12);
}

// The motion check as a stage: a planned motion, then the same motion held to a tighter
// curve and placed beside a new object; each failure is a reason with its stretch.
TEST(MotionCheckStage, ReportsTheFirstFailingStretchAndWhy) {
  const Cell& cell = testing::paper_cell();
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess);
  const TimingResult& timing = *plan.timing;
  const MotionCheckResult free = check_delivered_motion(PlanningProblem(cell), plan.points, timing, nullptr);
  EXPECT_EQ(free.failure, MotionFailure::kNone);
  EXPECT_EQ(free.failed_stretch, -1);
  EXPECT_GT(free.deviation.position, 0.0);
  // Held to 1 µm from C: the first stretch that departs more fails, as a deviation.
  Cell tight = cell;
  tight.planner.max_deviation = 1e-6;
  const MotionCheckResult dev = check_delivered_motion(PlanningProblem(tight), plan.points, timing, nullptr);
  EXPECT_EQ(dev.failure, MotionFailure::kDeviation);
  EXPECT_GE(dev.failed_stretch, 0);
  EXPECT_EQ(describe_failure(dev), "deviation");
  // A 4 cm box where the hand passes in the middle of stretch 6: a collision there, named.
  const int k = 6;
  Eigen::VectorXd q, qd, qdd;
  timing.trajectory.evaluate(0.5 * (timing.knot_of_support_point[k] + timing.knot_of_support_point[k + 1]), q, qd, qdd);
  Cell blocked = cell;
  WorldObject box;
  box.name = "intruder";
  box.geometry.shape = Geometry::Shape::kBox;
  box.geometry.box_size = Eigen::Vector3d::Constant(0.04);
  box.X_WO.translation() = tool_pose(cell.robot, cell.group, q).translation();
  blocked.objects.push_back(box);
  const CollisionScene scene(blocked);
  CollisionChecker checker(scene);
  const MotionCheckResult hit = check_delivered_motion(PlanningProblem(blocked), plan.points, timing, &checker);
  EXPECT_EQ(hit.failure, MotionFailure::kCollision);
  EXPECT_LE(hit.failed_stretch, k);
  EXPECT_EQ(hit.contact.body_b, "intruder");
  EXPECT_EQ(describe_failure(hit).rfind("collision: ", 0), 0u) << describe_failure(hit);
  EXPECT_NE(describe_failure(hit).find("intruder"), std::string::npos) << describe_failure(hit);
  // The stretches are checked on the run's threads and merged in order: the same first
  // failure, contact, deviation, approaches and query counts on any number of threads,
  // for the blocked motion and the free one.
  for (const Cell* c : std::vector<const Cell*>{&blocked, &cell}) {
    std::optional<MotionCheckResult> first;
    std::optional<long long> first_queries;
    const CollisionScene s(*c);
    for (int threads : {1, 2, 3}) {
      PlanningProblem problem(*c);
      problem.planner.threads = threads;
      CollisionChecker ch(s);
      const MotionCheckResult r = check_delivered_motion(problem, plan.points, timing, &ch, kApproachResolution);
      if (!first) {
        first = r;
        first_queries = ch.distance_queries();
        continue;
      }
      EXPECT_EQ(r.failed_stretch, first->failed_stretch) << threads;
      EXPECT_EQ(r.failure, first->failure) << threads;
      EXPECT_EQ(r.contact.distance, first->contact.distance) << threads;
      EXPECT_EQ(r.closest.distance, first->closest.distance) << threads;
      EXPECT_EQ(r.closest_time, first->closest_time) << threads;
      EXPECT_EQ(r.deviation.position, first->deviation.position) << threads;
      EXPECT_EQ(r.collision_checks, first->collision_checks) << threads;
      ASSERT_EQ(r.approaches.size(), first->approaches.size()) << threads;
      for (std::size_t i = 0; i < r.approaches.size(); ++i) {
        EXPECT_EQ(r.approaches[i].contact.distance, first->approaches[i].contact.distance) << threads;
        EXPECT_EQ(r.approaches[i].time, first->approaches[i].time) << threads;
      }
      EXPECT_EQ(ch.distance_queries(), *first_queries) << threads;
    }
    EXPECT_EQ(first->failed_stretch >= 0, c == &blocked);
  }
}

TEST(CollisionPlanning, DirectMoveFromP2ToP10CollidesWithTheObstacle) {
  Cell cell = paper_subset({"P2", "P10"});
  cell.start.reset();
  const Plan plan = plan_with_collision(cell);
  EXPECT_EQ(plan.status, PlanStatus::kNoSequence);
  ASSERT_EQ(plan.collision.blocked_edges.size(), 4u);  // both configurations, both ways
  for (const BlockedEdge& b : plan.collision.blocked_edges) EXPECT_EQ(b.contact.body_b, "obstacle");
  bool named = false;
  for (const std::string& d : plan.diagnosis) named |= d.find("P2 configuration") != std::string::npos && d.find("obstacle") != std::string::npos;
  EXPECT_TRUE(named);
  // Without the obstacle the same task is planned.
  cell.objects.erase(cell.objects.begin() + 1);
  EXPECT_EQ(plan_with_collision(cell).status, PlanStatus::kSuccess);
}

TEST(CollisionPlanning, ABlockedSupportPointIsNamed) {
  Cell cell = testing::paper_cell();
  WorldObject block;
  block.name = "crate";
  block.geometry.shape = Geometry::Shape::kBox;
  block.geometry.box_size = Eigen::Vector3d(0.06, 0.06, 0.06);
  block.X_WO.translation() = cell.support_points[5].target.p_WT;  // around P6
  cell.objects.push_back(block);
  const Plan plan = plan_with_collision(cell);
  EXPECT_EQ(plan.status, PlanStatus::kNoSequence);
  EXPECT_EQ(plan.collision.infeasible_nodes, 2);  // P6's two configurations only
  bool named = false;
  for (const std::string& d : plan.diagnosis) named |= d.find("support point P6: every configuration collides") != std::string::npos;
  EXPECT_TRUE(named) << plan.diagnosis.front();
  // plan.json-level data: the infeasible configurations keep their bodies.
  for (const ContactReport& c : plan.points[5].contacts) {
    EXPECT_TRUE(c.collision);
    EXPECT_EQ(c.body_b, "crate");
  }
}

TEST(CollisionPlanning, EveryPairThatBlocksASupportPointIsNamedInOneRun) {
  // Two boxes around P6: the diagnosis names both pairs, with how many of the point's
  // configurations each blocks — not one pair per run.
  Cell cell = testing::paper_cell();
  for (const char* name : {"crate", "bin"}) {
    WorldObject block;
    block.name = name;
    block.geometry.shape = Geometry::Shape::kBox;
    block.geometry.box_size = Eigen::Vector3d(0.06, 0.06, 0.06);
    block.X_WO.translation() = cell.support_points[5].target.p_WT;
    cell.objects.push_back(block);
  }
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kNoSequence);
  std::string p6;
  for (const std::string& d : plan.diagnosis) {
    if (d.rfind("support point P6: every configuration collides: ", 0) == 0) p6 = d;
  }
  ASSERT_FALSE(p6.empty()) << plan.diagnosis.front();
  EXPECT_NE(p6.find("/ crate (in all 2 of 2 configurations"), std::string::npos) << p6;
  EXPECT_NE(p6.find("/ bin (in all 2 of 2 configurations"), std::string::npos) << p6;
}

TEST(CollisionChecking, CollidingPairsListsEveryPairTheFirstContactHides) {
  Cell cell = testing::paper_cell();
  const Eigen::Vector3d at = cell.support_points[5].target.p_WT;
  for (const char* name : {"crate", "bin"}) {
    WorldObject block;
    block.name = name;
    block.geometry.shape = Geometry::Shape::kBox;
    block.geometry.box_size = Eigen::Vector3d(0.06, 0.06, 0.06);
    block.X_WO.translation() = at;
    cell.objects.push_back(block);
  }
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const std::vector<SupportPointResult> points = elmo(PlanningProblem(cell));
  const Eigen::VectorXd& q = points[5].ik.configurations.front().q;
  const ContactReport first = checker.check_configuration(q);
  ASSERT_TRUE(first.collision);
  const std::vector<ContactReport> all = checker.colliding_pairs(q, Holding{});
  ASSERT_GE(all.size(), 2u);
  int crate = 0, bin = 0;
  for (const ContactReport& c : all) {
    EXPECT_TRUE(c.collision);
    EXPECT_LE(c.distance, c.clearance + 1e-5);
    crate += c.body_b == "crate";
    bin += c.body_b == "bin";
  }
  EXPECT_GE(crate, 1);
  EXPECT_GE(bin, 1);
  // Far from everything: none.
  EXPECT_TRUE(checker.colliding_pairs(points[0].ik.configurations.front().q, Holding{}).empty());
}

TEST(CollisionPlanning, LazyEqualsEagerOnSeededRandomCells) {
  Rng rng(77);
  int differing_graphs = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Cell cell = testing::paper_cell();
    if (trial % 2) cell.start.reset();
    cell.planner.selection = Selection::kProxy;
    const int boxes = 1 + static_cast<int>(rng.next() % 4);
    for (int b = 0; b < boxes; ++b) {
      WorldObject o;
      o.name = "box" + std::to_string(b);
      o.geometry.shape = Geometry::Shape::kBox;
      o.geometry.box_size = Eigen::Vector3d(rng.uniform(0.02, 0.12), rng.uniform(0.02, 0.12), rng.uniform(0.02, 0.3));
      const double r = rng.uniform(0.15, 0.5), th = rng.uniform(0.8, 2.4);
      o.X_WO.translation() = Eigen::Vector3d(r * std::cos(th), r * std::sin(th), rng.uniform(0.0, 0.7));
      cell.objects.push_back(o);
    }
    const CollisionScene scene(cell);
    CollisionChecker lazy_checker(scene), eager_checker(scene);
    Cell eager_cell = cell;
    eager_cell.planner.lazy_edges = false;
    const Plan lazy = plan_cell(cell, &lazy_checker);
    const Plan eager = plan_cell(eager_cell, &eager_checker);
    ASSERT_EQ(lazy.status, eager.status) << "trial " << trial;
    EXPECT_EQ(lazy.minpath.found, eager.minpath.found);
    if (lazy.minpath.found) {
      EXPECT_EQ(lazy.minpath.sequence, eager.minpath.sequence) << "trial " << trial;
      EXPECT_NEAR(lazy.minpath.cost, eager.minpath.cost, 1e-12);
    }
    EXPECT_LE(lazy.collision.edge_checks, eager.collision.edge_checks);
    differing_graphs += eager.collision.blocked_edges.empty() ? 0 : 1;
  }
  EXPECT_GT(differing_graphs, 2);  // the random boxes do block edges
}

TEST(CollisionPlanning, ReducedPaperCellRegainsThePaperPoints) {
  const Cell cell = load_cell(testing::source_path("cells/paper_pick_place_reduced.yaml"));
  ASSERT_EQ(cell.support_points.size(), 6u);
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << plan.diagnosis.front();
  EXPECT_GT(plan.insertions, 0);
  // The paper's hand-placed P3, P5, P6, P7 and P9 sit at λ = 0.3, 0.45, 0.5, 0.55, 0.7
  // of the reduced curve (midpoints, quarter points); cellplan inserts points there.
  for (double lambda : {0.3, 0.45, 0.5, 0.55, 0.7}) {
    bool found = false;
    for (const SupportPointResult& p : plan.points) found |= p.point.inserted && std::abs(p.point.lambda - lambda) < 1e-12;
    EXPECT_TRUE(found) << "lambda " << lambda;
  }
  for (const DeviationReport& d : plan.deviation) EXPECT_LE(d.position, cell.planner.max_deviation);
  EXPECT_LE(plan.trajectory_deviation.position, cell.planner.max_deviation);
  // Every inserted point lies on C: its target interpolates its neighbours.
  for (std::size_t k = 1; k + 1 < plan.points.size(); ++k) {
    if (!plan.points[k].point.inserted) continue;
    EXPECT_GT(plan.points[k].point.lambda, plan.points[k - 1].point.lambda);
    EXPECT_LT(plan.points[k].point.lambda, plan.points[k + 1].point.lambda);
  }
}

TEST(CollisionPlanning, InsertionBoundFailsWithAClearMessage) {
  Cell cell = load_cell(testing::source_path("cells/paper_pick_place_reduced.yaml"));
  cell.planner.max_insertions = 2;
  const Plan plan = plan_with_collision(cell);
  EXPECT_EQ(plan.status, PlanStatus::kNoSequence);
  ASSERT_FALSE(plan.diagnosis.empty());
  EXPECT_NE(plan.diagnosis.back().find("planner.max_insertions = 2"), std::string::npos) << plan.diagnosis.back();
}

TEST(CollisionPlanning, ASplineThatCollidesIsRepairedByInsertion) {
  // An obstacle where the timed spline bulges away from the straight elementary
  // motions: the joint-space lines are free, the delivered spline is not.
  Cell cell = testing::paper_cell();
  const Plan free_plan = plan_with_collision(cell);
  ASSERT_EQ(free_plan.status, PlanStatus::kSuccess);
  const Trajectory& tr = free_plan.timing->trajectory;
  // The sample of largest deviation from the chord of its stretch.
  double worst = 0;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  Eigen::VectorXd q, qd, qdd;
  const auto& knots = free_plan.timing->knot_of_support_point;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const Eigen::Vector3d a = free_plan.points[k].point.target.p_WT, b = free_plan.points[k + 1].point.target.p_WT;
    for (int i = 1; i < 50; ++i) {
      tr.evaluate(knots[k] + (knots[k + 1] - knots[k]) * i / 50.0, q, qd, qdd);
      const Eigen::Vector3d p = tool_pose(cell.robot, cell.group, q).translation();
      const double u = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      const double d = (a + u * (b - a) - p).norm();
      if (d > worst) {
        worst = d;
        at = p;
      }
    }
  }
  ASSERT_GT(worst, 0.02);
  WorldObject bead;
  bead.name = "bead";
  bead.geometry.shape = Geometry::Shape::kSphere;
  bead.geometry.radius = 0.004;
  bead.X_WO.translation() = at;
  cell.objects.push_back(bead);
  const Plan plan = plan_with_collision(cell);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.back());
  EXPECT_GT(plan.insertions, 0);
  EXPECT_GT(plan.collision.path_checks, free_plan.collision.path_checks);
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const Trajectory& t2 = plan.timing->trajectory;
  for (int i = 0; i <= 3000; ++i) {
    t2.evaluate(t2.duration() * i / 3000, q, qd, qdd);
    EXPECT_FALSE(checker.check_configuration(q).collision) << i;
  }
}

}  // namespace
}  // namespace cellplan
