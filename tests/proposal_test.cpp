// OMPL's support-curve proposals for pick-and-place tasks.
#include "cellplan/elmo.h"
#include "cellplan/joint_roadmap.h"
#include "cellplan/pipeline.h"
#include "cellplan/support_curve_proposal.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include <limits>

#include <gtest/gtest.h>

#include "cellplan/cell_loader.h"
#include "cellplan/collision_scene.h"
#include "cellplan/forward_kinematics.h"
#include "test_support.h"

namespace cellplan {
namespace {

const Cell& pick_cell() {
  static const Cell cell = load_cell(testing::source_path("cells/pick_around_obstacle.yaml"));
  return cell;
}

/// The timed motion collides nowhere on `samples` + 1 evenly spaced times.
/// The pick cell's blocked transfer: post-pick's first configuration, and every
/// configuration of pre-place.
std::pair<Eigen::VectorXd, std::vector<Eigen::VectorXd>> blocked_transfer(const Cell& cell) {
  const auto ends = elmo(PlanningProblem(cell));
  std::vector<Eigen::VectorXd> goals;
  for (const Configuration& c : ends[2].ik.configurations) goals.push_back(c.q);
  return {ends[1].ik.configurations.front().q, goals};
}

void expect_collision_free(CollisionChecker& checker, const Trajectory& tr, int samples) {
  Eigen::VectorXd q, qd, qdd;
  for (int i = 0; i <= samples; ++i) {
    tr.evaluate(tr.duration() * i / samples, q, qd, qdd);
    EXPECT_FALSE(checker.check_configuration(q).collision) << "t = " << tr.duration() * i / samples;
  }
}

TEST(Proposal, PickAndPlaceTaskExpandsToItsGivenPoses) {
  const Cell& cell = pick_cell();
  ASSERT_TRUE(cell.pick_and_place);
  ASSERT_EQ(cell.support_points.size(), 4u);
  EXPECT_EQ(cell.support_points[0].label, "pick");
  EXPECT_EQ(cell.support_points[1].label, "post-pick");
  EXPECT_EQ(cell.support_points[2].label, "pre-place");
  EXPECT_EQ(cell.support_points[3].label, "place");
  // The retreat is the paper's P2 (5 cm above P1), the approach its P10 (5 cm inward).
  const Cell& paper = testing::paper_cell();
  EXPECT_LT((cell.support_points[1].target.p_WT - paper.support_points[1].target.p_WT).norm(), 1e-12);
  EXPECT_LT((cell.support_points[2].target.p_WT - paper.support_points[9].target.p_WT).norm(), 1e-12);
  EXPECT_LT((*cell.support_points[2].target.R_WT - *paper.support_points[9].target.R_WT).norm(), 1e-12);
}

TEST(Proposal, ProposedCurveIsCollisionFreeAndReachableAndTheTimedMotionToo) {
  const Cell& cell = pick_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const Plan plan = plan_task(cell, &checker);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.back());
  ASSERT_EQ(plan.stretches.size(), 3u);
  EXPECT_FALSE(plan.stretches[0].proposed);
  EXPECT_TRUE(plan.stretches[1].proposed);  // the transfer around the obstacle
  EXPECT_FALSE(plan.stretches[2].proposed);
  EXPECT_EQ(plan.stretches[1].planner, "RRTConnect");
  EXPECT_GT(plan.stretches[1].support_points, 3);
  int proposed = 0;
  for (const SupportPointResult& p : plan.points) {
    if (p.point.curve != CurveKind::kTraced) continue;
    proposed += p.point.inserted ? 0 : 1;  // points inserted on the trace are proposed too
    // Reachable, with a collision-free configuration, and exactly on the proposed trace.
    ASSERT_FALSE(p.ik.configurations.empty()) << p.point.label;
    bool free = false;
    for (const ContactReport& c : p.contacts) free |= !c.collision;
    EXPECT_TRUE(free) << p.point.label;
  }
  EXPECT_EQ(proposed, plan.stretches[1].support_points);
  // The planned elementary motions are free (the lazy search checked them) and so is
  // the timed spline, on dense sampling.
  expect_collision_free(checker, plan.timing->trajectory, 4000);
  EXPECT_LE(plan.timing->max_velocity.cwiseQuotient(cell.planner.velocity_limits).maxCoeff(), 1 + 1e-9);
}

TEST(Proposal, JointPathIsCollisionFreeBetweenItsWaypoints) {
  const Cell& cell = pick_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const auto ends = elmo(PlanningProblem(cell));
  for (const std::string name : {"RRTConnect", "RRTstar"}) {
    ProposalOptions opt = cell.planner.proposal;
    opt.planner = name;
    opt.max_iterations = name == "RRTstar" ? 300 : opt.max_iterations;  // an optimising planner runs to its bound
    opt.time_limit = 3.0;
    std::vector<Eigen::VectorXd> starts, goals;
    for (const Configuration& c : ends[1].ik.configurations) starts.push_back(c.q);
    for (const Configuration& c : ends[2].ik.configurations) goals.push_back(c.q);
    const JointPathProposal p = propose_joint_path(cell, checker, {starts.front()}, goals, opt, 1);
    ASSERT_TRUE(p.solved) << name << ": " << p.message;
    ASSERT_GE(p.waypoints.size(), 2u);
    EXPECT_EQ(p.waypoints.front(), starts.front());
    for (std::size_t i = 0; i + 1 < p.waypoints.size(); ++i) {
      EXPECT_TRUE(checker.check_motion(p.waypoints[i], p.waypoints[i + 1]).feasible) << name << " segment " << i;
      EXPECT_TRUE(cell.group.limits.contains(p.waypoints[i], 1e-12));
    }
    // The support points lie on the guided point's trace of that path.
    const auto pts = support_points_along(cell, p.waypoints, 0.05, 0.3, 0.6, "C.");
    ASSERT_FALSE(pts.empty());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_GT(pts[i].lambda, 0.3);
      EXPECT_LT(pts[i].lambda, 0.6);
      if (i) {
        EXPECT_GT(pts[i].lambda, pts[i - 1].lambda);
      }
      // Its task coordinates reproduce the exact pose of the trace.
      const PoseTarget t = make_target(cell.coordinates, cell.orientation, pts[i].point);
      EXPECT_LT((t.p_WT - pts[i].target.p_WT).norm(), 1e-9);
      EXPECT_LT((*t.R_WT - *pts[i].target.R_WT).norm(), 1e-9);
    }
  }
}

// The shortcuts for the traversal time τ (planner.proposal.timed_shortcuts) never make a
// proposed path slower by τ, keep it collision-free and within the limits, and are the
// same for the same seed; on these seeds they make it faster.
TEST(Proposal, TimedShortcutsShortenTheTraversalTimeAndKeepThePathFree) {
  const Cell& cell = pick_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const auto [start, goals] = blocked_transfer(cell);
  auto tau = [&](const JointPathProposal& p) {
    double t = 0;
    for (std::size_t i = 0; i + 1 < p.waypoints.size(); ++i) {
      t += (p.waypoints[i + 1] - p.waypoints[i]).cwiseAbs().cwiseQuotient(cell.planner.velocity_limits).maxCoeff();
    }
    return t;
  };
  int faster = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    ProposalOptions plain = cell.planner.proposal, timed = plain;
    plain.timed_shortcuts = 0;
    timed.timed_shortcuts = 50;
    const JointPathProposal a = propose_joint_path(cell, checker, {start}, goals, plain, seed);
    const JointPathProposal b = propose_joint_path(cell, checker, {start}, goals, timed, seed);
    const JointPathProposal again = propose_joint_path(cell, checker, {start}, goals, timed, seed);
    ASSERT_TRUE(a.solved && b.solved) << seed;
    EXPECT_EQ(b.waypoints, again.waypoints) << "seed " << seed;
    EXPECT_LE(tau(b), tau(a) + 1e-12) << "seed " << seed;
    faster += tau(b) < tau(a) - 1e-6 ? 1 : 0;
    EXPECT_EQ(b.waypoints.front(), start);
    for (std::size_t i = 0; i + 1 < b.waypoints.size(); ++i) {
      EXPECT_TRUE(checker.check_motion(b.waypoints[i], b.waypoints[i + 1]).feasible) << "seed " << seed << " segment " << i;
      EXPECT_TRUE(cell.group.limits.contains(b.waypoints[i + 1], 1e-12));
    }
  }
  EXPECT_GE(faster, 3) << "of 6 seeds";
}

// Pulling a proposed path taut for τ (pull_joint_path, relax_joint_path) keeps its
// ends, never makes τ grow, leaves every segment free by the continuous check, keeps
// the relaxed points 1 cm off the obstacles, gives the same path twice, and on these
// seeds makes τ shorter than OMPL's simplifier and the timed shortcuts left it.
TEST(Proposal, RelaxingAProposalShortensTauKeepsItFreeAndIsDeterministic) {
  const Cell& cell = pick_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const auto [start, goals] = blocked_transfer(cell);
  const Eigen::VectorXd inv_v = cell.planner.velocity_limits.cwiseInverse();
  int shorter = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const JointPathProposal p = propose_joint_path(cell, checker, {start}, goals, cell.planner.proposal, seed);
    ASSERT_TRUE(p.solved) << seed;
    const std::vector<Eigen::VectorXd> pulled = pull_joint_path(checker, p.waypoints);
    const std::vector<Eigen::VectorXd> relaxed = relax_joint_path(checker, pulled, inv_v, 0.1, 8, 0.01);
    EXPECT_EQ(relaxed, relax_joint_path(checker, pulled, inv_v, 0.1, 8, 0.01)) << "seed " << seed;
    EXPECT_LE(traversal_time(pulled, inv_v), traversal_time(p.waypoints, inv_v) + 1e-12) << "seed " << seed;
    EXPECT_LE(traversal_time(relaxed, inv_v), traversal_time(pulled, inv_v) + 1e-12) << "seed " << seed;
    shorter += traversal_time(relaxed, inv_v) < traversal_time(p.waypoints, inv_v) - 1e-3 ? 1 : 0;
    ASSERT_GE(relaxed.size(), 2u);
    EXPECT_EQ(relaxed.front(), p.waypoints.front());
    EXPECT_EQ(relaxed.back(), p.waypoints.back());
    for (std::size_t i = 0; i + 1 < relaxed.size(); ++i) {
      EXPECT_TRUE(checker.check_motion(relaxed[i], relaxed[i + 1]).feasible) << "seed " << seed << " segment " << i;
      EXPECT_TRUE(cell.group.limits.contains(relaxed[i + 1], 1e-12));
    }
    // Its interior corners are points that moved (1 cm off) or OMPL's (already free).
    for (std::size_t i = 1; i + 1 < relaxed.size(); ++i) {
      EXPECT_FALSE(checker.check_configuration(relaxed[i]).collision) << "seed " << seed << " point " << i;
    }
  }
  EXPECT_GE(shorter, 4) << "of 6 seeds";
  // No sweeps: the path as it came.
  const JointPathProposal p = propose_joint_path(cell, checker, {start}, goals, cell.planner.proposal, 1);
  EXPECT_EQ(relax_joint_path(checker, p.waypoints, inv_v, 0.1, 0, 0.01), p.waypoints);
}

// The Halton sequence: radical inverses in bases 2, 3, 5, ...
TEST(Roadmap, HaltonPointsAreTheRadicalInverses) {
  EXPECT_EQ(halton_point(1, 3), Eigen::Vector3d(0.5, 1.0 / 3, 0.2));
  EXPECT_EQ(halton_point(2, 2), Eigen::Vector2d(0.25, 2.0 / 3));
  const Eigen::VectorXd p = halton_point(11, 2);  // 11 = 1011₂ = 102₃
  EXPECT_DOUBLE_EQ(p[0], 1.0 / 2 + 1.0 / 4 + 0.0 / 8 + 1.0 / 16);
  EXPECT_DOUBLE_EQ(p[1], 2.0 / 3 + 0.0 / 9 + 1.0 / 27);
  for (int k = 1; k < 500; ++k) {
    const Eigen::VectorXd x = halton_point(k, 6);
    EXPECT_TRUE((x.array() > 0).all() && (x.array() < 1).all()) << k;
  }
}

// The roadmap's paths on the pick cell's blocked transfer: from the start to a goal,
// every motion free by the continuous check and inside the limits, each alternative
// avoiding the interior points of those before, the first the τ-shortest, and the same
// every time (no seed is involved).
TEST(Roadmap, PathsAreFreeDistinctAndDeterministic) {
  const Cell& cell = pick_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const auto [start, goals] = blocked_transfer(cell);
  ASSERT_FALSE(checker.check_motion(start, goals.front()).feasible) << "the straight motion is blocked";
  RoadmapOptions options;
  const std::vector<JointPathProposal> paths = roadmap_joint_paths(cell, checker, {start}, goals, options);
  ASSERT_EQ(paths.size(), static_cast<std::size_t>(options.alternatives));
  const Eigen::VectorXd inv_v = cell.planner.velocity_limits.cwiseInverse();
  std::vector<Eigen::VectorXd> interior;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const JointPathProposal& p = paths[k];
    ASSERT_TRUE(p.solved) << k << ": " << p.message;
    ASSERT_GE(p.waypoints.size(), 3u);
    EXPECT_EQ(p.waypoints.front(), start);
    EXPECT_TRUE(std::find(goals.begin(), goals.end(), p.waypoints.back()) != goals.end());
    for (std::size_t i = 0; i + 1 < p.waypoints.size(); ++i) {
      EXPECT_TRUE(checker.check_motion(p.waypoints[i], p.waypoints[i + 1]).feasible) << k << " segment " << i;
      EXPECT_TRUE(cell.group.limits.contains(p.waypoints[i + 1], 1e-12));
    }
    for (std::size_t i = 1; i + 1 < p.waypoints.size(); ++i) {
      EXPECT_TRUE(std::find(interior.begin(), interior.end(), p.waypoints[i]) == interior.end()) << k << " point " << i;
    }
    for (std::size_t i = 1; i + 1 < p.waypoints.size(); ++i) interior.push_back(p.waypoints[i]);
    if (k > 0) {
      EXPECT_GE(traversal_time(p.waypoints, inv_v), traversal_time(paths[0].waypoints, inv_v) - 1e-12);
    }
  }
  CollisionChecker fresh(scene);
  const std::vector<JointPathProposal> again = roadmap_joint_paths(cell, fresh, {start}, goals, options);
  for (std::size_t k = 0; k < paths.size(); ++k) EXPECT_EQ(again[k].waypoints, paths[k].waypoints) << k;
  // A roadmap too coarse to get round: no path, and a message saying so.
  options.points = 3;
  const std::vector<JointPathProposal> none = roadmap_joint_paths(cell, checker, {start}, goals, options);
  EXPECT_FALSE(none.front().solved);
  EXPECT_NE(none.front().message.find("roadmap"), std::string::npos);
}

using testing::read_file;

std::string cell_text(const std::string& extra_objects, const std::string& place, const std::string& limits) {
  std::string t = read_file(testing::source_path("cells/pick_around_obstacle.yaml"));
  auto rep = [&](const std::string& from, const std::string& to) {
    const auto pos = t.find(from);
    if (pos == std::string::npos) throw std::runtime_error(from);
    t.replace(pos, from.size(), to);
  };
  rep("urdf: robots/paper_arm.urdf", "urdf: " + testing::source_path("cells/robots/paper_arm.urdf"));
  rep("mesh: ../meshes/tray.stl", "mesh: " + testing::source_path("meshes/tray.stl"));
  rep("mesh: ../meshes/obstacle.stl", "mesh: " + testing::source_path("meshes/obstacle.stl") + "\n" +
                                          "    pose: {xyz: [0.0, 0.42, 0.0], rpy: [0, 0, 0]}\n" + extra_objects + "#");
  if (!place.empty()) rep("place: {r: 0.40, zeta: 0.55, theta: 2.0943951023931957, chi: 1.5707963267948966}", place);
  rep("    time_limit: 5.0\n", limits);
  return t;
}

struct CliRun {
  int status;
  std::string output;
};

CliRun run_cell(const std::string& text, const std::string& extra = "") {
  const std::string dir = testing::make_temp_dir();
  const std::string cell = dir + "/cell.yaml";
  std::ofstream(cell) << text;
  CliRun r;
  r.status = testing::run_command(std::string(CELLPLAN_BINARY) + " plan " + cell + " --out " + dir + "/out " + extra, &r.output);
  return r;
}

TEST(Proposal, SameSeedSamePlanDifferentSeedsValidPlans) {
  const std::string cell = testing::source_path("cells/pick_around_obstacle.yaml");
  const std::string dir = testing::make_temp_dir();
  auto run = [&](const std::string& out, const std::string& seed) {
    std::string output;
    const int status = testing::run_command(std::string(CELLPLAN_BINARY) + " plan " + cell + " --out " + dir + "/" + out +
                                                " --quiet --seed " + seed, &output);
    return status;
  };
  ASSERT_EQ(run("a", "7"), 0);
  ASSERT_EQ(run("b", "7"), 0);
  auto strip = [](const std::string& s) { return s.substr(0, s.find("\"timings_ms\"")); };
  auto strip_times = [](std::string s) {
    // Planning times of the proposals differ between runs; everything else must not.
    for (auto pos = s.find("\"planning_ms\": "); pos != std::string::npos; pos = s.find("\"planning_ms\": ", pos + 1)) {
      s.erase(pos, s.find(',', pos) - pos);
    }
    return s;
  };
  EXPECT_EQ(strip_times(strip(read_file(dir + "/a/plan.json"))), strip_times(strip(read_file(dir + "/b/plan.json"))));
  for (const char* seed : {"2", "3"}) {
    EXPECT_EQ(run(std::string("s") + seed, seed), 0) << "seed " << seed;
    Json json = testing::read_json(dir + "/s" + seed + "/plan.json");
    EXPECT_EQ(json["status"], "success");
    int proposed = 0;
    for (const Json& st : json["stretches"]) proposed += st["curve"] == "proposed";
    EXPECT_GT(proposed, 0) << "seed " << seed;
  }
}

// OMPL's seed is process-global: a plan must not depend on what was planned before it
// in the same process (the bench repeats plans; a library user plans many cells).
TEST(Proposal, SameSeedSamePlanWithinOneProcess) {
  Cell cell = pick_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const Plan first = plan_task(cell, &checker);
  cell.planner.seed = 3;
  const Plan other = plan_task(cell, &checker);
  cell.planner.seed = pick_cell().planner.seed;
  const Plan again = plan_task(cell, &checker);
  ASSERT_EQ(first.status, PlanStatus::kSuccess);
  ASSERT_EQ(other.status, PlanStatus::kSuccess);
  ASSERT_EQ(again.status, PlanStatus::kSuccess);
  ASSERT_EQ(first.points.size(), again.points.size());
  for (std::size_t k = 0; k < first.points.size(); ++k) {
    EXPECT_EQ(first.points[k].point.target.p_WT, again.points[k].point.target.p_WT) << k;  // bit for bit
  }
  EXPECT_EQ(first.path.sequence, again.path.sequence);
  EXPECT_EQ(first.timing->trajectory.duration(), again.timing->trajectory.duration());
  Eigen::VectorXd qa, qda, qdda, qb, qdb, qddb;
  for (int i = 0; i <= 100; ++i) {
    const double t = first.timing->trajectory.duration() * i / 100;
    first.timing->trajectory.evaluate(t, qa, qda, qdda);
    again.timing->trajectory.evaluate(t, qb, qdb, qddb);
    EXPECT_EQ(qa, qb) << t;
  }
}

// Several proposals: each timed, the fastest kept; the first is the single proposal's, so
// a count of 1 is today's plan; the same plan with 1 and 2 threads; the chosen plan's
// motion collision-free on dense sampling.
TEST(Proposal, SeveralProposalsKeepTheFastestDeterministically) {
  Cell cell = pick_cell();
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  EXPECT_EQ(cell.planner.proposal.count, 4) << "the default";
  cell.planner.proposal.count = 1;
  const Plan one = plan_task(cell, &checker);
  ASSERT_EQ(one.status, PlanStatus::kSuccess);
  cell.planner.proposal.count = 4;
  cell.planner.threads = 1;
  const Plan four = plan_task(cell, &checker);
  ASSERT_EQ(four.status, PlanStatus::kSuccess);
  cell.planner.threads = 2;
  const Plan four_again = plan_task(cell, &checker);
  const StretchReport& r = four.stretches[1];
  ASSERT_TRUE(r.proposed);
  EXPECT_EQ(r.proposals, 4);
  EXPECT_TRUE(r.roadmap);
  const int roadmap = cell.planner.proposal.roadmap_alternatives;
  ASSERT_EQ(r.proposal_durations.size(), static_cast<std::size_t>(4 + roadmap)) << "OMPL's, then the roadmap's";
  double best = std::numeric_limits<double>::infinity();
  int argmin = -1;
  for (int i = 0; i < 4 + roadmap; ++i) {
    const double d = r.proposal_durations[static_cast<std::size_t>(i)];
    if (d < best) {
      best = d;
      argmin = i;
    }
  }
  EXPECT_EQ(r.chosen_proposal, argmin) << "the fastest stretch is kept, the lower index on ties";
  // Proposal 0 is the single proposal: the same curve.
  if (r.chosen_proposal == 0) {
    EXPECT_EQ(four.timing->duration, one.timing->duration);
  }
  EXPECT_EQ(one.stretches[1].proposals, 1);
  EXPECT_FALSE(one.stretches[1].roadmap) << "a single proposal is OMPL's alone";
  EXPECT_EQ(one.stretches[1].chosen_proposal, 0);
  ASSERT_EQ(one.stretches[1].proposal_durations.size(), 1u);
  // The roadmap's proposals do not depend on the seed: another seed, the same durations
  // (to rounding: their timing runs the seeded numeric ELMO on the same points).
  cell.planner.seed = 7;
  const Plan other_seed = plan_task(cell, &checker);
  ASSERT_EQ(other_seed.status, PlanStatus::kSuccess);
  const auto& d7 = other_seed.stretches[1].proposal_durations;
  ASSERT_EQ(d7.size(), r.proposal_durations.size());
  int timed = 0;
  for (std::size_t i = 4; i < d7.size(); ++i) {
    if (std::isnan(r.proposal_durations[i])) {
      EXPECT_TRUE(std::isnan(d7[i])) << i;
    } else {
      EXPECT_NEAR(d7[i], r.proposal_durations[i], 1e-9) << i;
    }
    timed += std::isfinite(d7[i]) ? 1 : 0;
  }
  EXPECT_GE(timed, 1);
  // So every seed's plan is at least as fast as the roadmap's best (its ranked duration).
  double roadmap_best = HUGE_VAL;
  for (std::size_t i = 4; i < d7.size(); ++i) {
    if (std::isfinite(d7[i])) roadmap_best = std::min(roadmap_best, d7[i]);
  }
  EXPECT_LE(other_seed.timing->duration, roadmap_best + 1e-9);
  EXPECT_LE(four.timing->duration, roadmap_best + 1e-9);
  // Deterministic whatever the thread count: bit for bit.
  ASSERT_EQ(four_again.status, PlanStatus::kSuccess);
  EXPECT_EQ(four.path.sequence, four_again.path.sequence);
  EXPECT_EQ(four.timing->duration, four_again.timing->duration);
  const auto& d1 = four.stretches[1].proposal_durations;
  const auto& d2 = four_again.stretches[1].proposal_durations;
  ASSERT_EQ(d1.size(), d2.size());
  for (std::size_t i = 0; i < d1.size(); ++i) {
    EXPECT_TRUE(d1[i] == d2[i] || (std::isnan(d1[i]) && std::isnan(d2[i]))) << i;  // NaN: not timed
  }
  expect_collision_free(checker, four.timing->trajectory, 2000);
}

// The paper's point curve cut to P1, P2, P10, P11: the straight P2 -> P10 runs through the
// obstacle, inserted points cannot pass it, so the stretch gets a proposed detour; the
// given points are kept, the motion is collision-free.
TEST(Proposal, ABlockedPointCurveGetsADetour) {
  std::string text;
  std::istringstream in(testing::paper_cell_text());
  for (std::string line; std::getline(in, line);) {
    bool drop = false;
    for (const char* p : {"# P3", "# P4", "# P5", "# P6", "# P7", "# P8", "# P9"}) drop |= line.find(p) != std::string::npos;
    if (!drop) text += line + "\n";
  }
  const std::string dir = testing::make_temp_dir();
  std::ofstream(dir + "/blocked.yaml") << text;
  const Cell cell = load_cell(dir + "/blocked.yaml");
  ASSERT_FALSE(cell.pick_and_place);
  ASSERT_EQ(cell.support_points.size(), 4u);
  const CollisionScene scene(cell);
  CollisionChecker checker(scene);
  const Plan straight = plan_cell(cell, &checker);
  ASSERT_EQ(straight.status, PlanStatus::kNoSequence) << "the given curve is blocked";
  const Plan plan = plan_task(cell, &checker);
  ASSERT_EQ(plan.status, PlanStatus::kSuccess) << (plan.diagnosis.empty() ? "" : plan.diagnosis.back());
  ASSERT_EQ(plan.stretches.size(), 3u);
  EXPECT_FALSE(plan.stretches[0].proposed);
  EXPECT_TRUE(plan.stretches[1].proposed);
  EXPECT_FALSE(plan.stretches[2].proposed);
  std::size_t given = 0;
  for (const SupportPointResult& p : plan.points) {
    if (p.point.curve == CurveKind::kTraced || p.point.inserted) continue;
    ASSERT_LT(given, cell.support_points.size());
    EXPECT_EQ(p.point.target.p_WT, cell.support_points[given].target.p_WT) << p.point.label;  // kept, bit for bit
    ++given;
  }
  EXPECT_EQ(given, 4u);
  bool warned = false;
  for (const std::string& w : plan.warnings) warned |= w.find("blocked between P2 -> P3") != std::string::npos;
  EXPECT_TRUE(warned);
  expect_collision_free(checker, plan.timing->trajectory, 2000);
}

TEST(Proposal, PlaceInsideTheObstacleFailsClearly) {
  const CliRun r = run_cell(cell_text("", "place: {r: 0.42, zeta: 0.25, theta: 1.5707963267948966, chi: 1.5707963267948966}",
                                      "    time_limit: 1.0\n    max_iterations: 2000\n"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("every configuration collides"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("obstacle"), std::string::npos) << r.output;
}

TEST(Proposal, EnclosedPlaceEndsWithinItsBoundAndFailsClearly) {
  // A wall along θ = π/2 from r = 0.09 outward and a roof at z = 0.70: the arm cannot
  // turn from θ = π/3 to 2π/3 (q1 cannot wrap), though both poses are free.
  const std::string walls =
      "  - name: wall\n    box: [0.01, 0.91, 0.70]\n    pose: {xyz: [0.0, 0.545, 0.35], rpy: [0, 0, 0]}\n"
      "  - name: roof\n    box: [2.0, 2.0, 0.02]\n    pose: {xyz: [0.0, 0.0, 0.71], rpy: [0, 0, 0]}\n";
  const CliRun r = run_cell(cell_text(walls, "", "    time_limit: 2.0\n    max_iterations: 400\n"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("RRTConnect found no collision-free motion within 400 iterations or 2 s"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("post-pick to pre-place"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace cellplan
