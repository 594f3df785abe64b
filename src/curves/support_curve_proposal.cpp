#include "cellplan/support_curve_proposal.h"

#include <algorithm>
#include <chrono>
#include <mutex>

#include "cellplan/detail/cpu_clock.h"
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <optional>
#include <sstream>

#include <ompl/base/Goal.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/RandomNumbers.h>

#include "cellplan/forward_kinematics.h"
#include "cellplan/holding.h"
#include "cellplan/parallel.h"
#include "cellplan/random.h"

namespace cellplan {
namespace detail {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Eigen::VectorXd to_vector(const ob::State* s, int n) {
  const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
  Eigen::VectorXd q(n);
  for (int a = 0; a < n; ++a) q[a] = rv->values[a];
  return q;
}

/// OMPL's motion check is ours: the continuous conservative-advancement check.
class ContinuousMotionValidator : public ob::MotionValidator {
 public:
  ContinuousMotionValidator(const ob::SpaceInformationPtr& si, FeasibilityChecker* checker, int n, Holding holding)
      : ob::MotionValidator(si), checker_(checker), n_(n), holding_(std::move(holding)) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = checker_->check_motion(to_vector(s1, n_), to_vector(s2, n_), holding_).feasible;
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::VectorXd a = to_vector(s1, n_), b = to_vector(s2, n_);
    const MotionReport r = checker_->check_motion(a, b, holding_);
    if (r.feasible) {
      valid_++;
      return true;
    }
    invalid_++;
    // The last valid state: just short of the first contact.
    const double t = std::max(0.0, r.s_blocked - 1e-3);
    if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, t, last_valid.first);
    last_valid.second = t;
    return false;
  }

 private:
  FeasibilityChecker* checker_;
  int n_;
  Holding holding_;
};

/// Traversal time under the velocity limits: τ of an elementary motion, the
/// paper's time criterion, as OMPL's path cost.
class TraversalTimeObjective : public ob::OptimizationObjective {
 public:
  TraversalTimeObjective(const ob::SpaceInformationPtr& si, Eigen::VectorXd inv_v)
      : ob::OptimizationObjective(si), inv_v_(std::move(inv_v)) {
    description_ = "traversal time under the velocity limits";
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    const auto* a = s1->as<ob::RealVectorStateSpace::StateType>();
    const auto* b = s2->as<ob::RealVectorStateSpace::StateType>();
    double t = 0;
    for (Eigen::Index i = 0; i < inv_v_.size(); ++i) t = std::max(t, std::abs(a->values[i] - b->values[i]) * inv_v_[i]);
    return ob::Cost(t);
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override { return motionCost(s1, s2); }

 private:
  Eigen::VectorXd inv_v_;
};

/// Held from the seed to the end of each OMPL search: with the seed global, two searches
/// at once (two plans of a layout sweep in one process) would draw from each other's
/// generator and no longer be reproducible.
std::mutex& ompl_mutex() {
  static std::mutex m;
  return m;
}

/// OMPL's seed is global: it reseeds the generator that seeds every ompl::RNG made
/// afterwards. Set before each proposal, whose planner, samplers and simplifier are all
/// made after it, so the same cell and seed give the same proposal however many were
/// planned before in this process (OMPL logs that reseeding "will not lead to
/// deterministic sampling", which holds only for RNGs that already exist; none do).
void seed_ompl(std::uint64_t seed) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed % 4294967291u + 1));
}

/// The joint-space problem: bounds from the joint limits, our validity and motion
/// checks, the start and goal configurations.
std::shared_ptr<og::SimpleSetup> make_setup(const Cell& cell, FeasibilityChecker& checker,
                                            const std::vector<Eigen::VectorXd>& starts,
                                            const std::vector<Eigen::VectorXd>& goals, const Holding& holding) {
  const int n = cell.group.dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int a = 0; a < n; ++a) {
    const double lo = cell.group.limits.lower()[a], hi = cell.group.limits.upper()[a];
    bounds.setLow(static_cast<unsigned>(a), std::isfinite(lo) ? lo : -M_PI);  // continuous joints: one turn
    bounds.setHigh(static_cast<unsigned>(a), std::isfinite(hi) ? hi : M_PI);
  }
  space->setBounds(bounds);
  auto setup = std::make_shared<og::SimpleSetup>(space);
  og::SimpleSetup& ss = *setup;
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  // A raw pointer: the checker is stored in the SpaceInformation itself, and a shared_ptr
  // captured here would keep it alive forever (LeakSanitizer found the cycle).
  ob::SpaceInformation* raw = si.get();
  ss.setStateValidityChecker([&checker, n, raw, holding](const ob::State* s) {
    return raw->satisfiesBounds(s) && !checker.check_configuration(detail::to_vector(s, n), holding).collision;
  });
  si->setMotionValidator(std::make_shared<detail::ContinuousMotionValidator>(si, &checker, n, holding));
  const ob::ProblemDefinitionPtr pdef = ss.getProblemDefinition();
  for (const Eigen::VectorXd& q : starts) {
    ob::ScopedState<ob::RealVectorStateSpace> s(space);
    for (int a = 0; a < n; ++a) s[static_cast<unsigned>(a)] = q[a];
    pdef->addStartState(s);
  }
  auto goal = std::make_shared<ob::GoalStates>(si);
  for (const Eigen::VectorXd& q : goals) {
    ob::ScopedState<ob::RealVectorStateSpace> s(space);
    for (int a = 0; a < n; ++a) s[static_cast<unsigned>(a)] = q[a];
    goal->addState(s);
  }
  ss.setGoal(goal);
  return setup;
}

}  // namespace
}  // namespace detail

JointPathProposal propose_joint_path(const Cell& cell, FeasibilityChecker& checker,
                                     const std::vector<Eigen::VectorXd>& starts,
                                     const std::vector<Eigen::VectorXd>& goals, const ProposalOptions& options,
                                     std::uint64_t seed, const Holding& holding) {
  namespace ob = ompl::base;
  namespace og = ompl::geometric;
  using Clock = std::chrono::steady_clock;
  const std::lock_guard<std::mutex> lock(detail::ompl_mutex());
  const auto t0 = Clock::now();
  JointPathProposal out;
  detail::seed_ompl(seed);
  const int n = cell.group.dof();
  const std::shared_ptr<og::SimpleSetup> setup = detail::make_setup(cell, checker, starts, goals, holding);
  og::SimpleSetup& ss = *setup;
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  const ob::ProblemDefinitionPtr pdef = ss.getProblemDefinition();
  ob::PlannerPtr planner;
  if (options.planner == "BITstar") planner = std::make_shared<og::BITstar>(si);
  else if (options.planner == "RRTstar") planner = std::make_shared<og::RRTstar>(si);
  else if (options.planner == "PRMstar") planner = std::make_shared<og::PRMstar>(si);
  else planner = std::make_shared<og::RRTConnect>(si);
  if (options.planner != "RRTConnect") {
    pdef->setOptimizationObjective(std::make_shared<detail::TraversalTimeObjective>(si, cell.planner.velocity_limits.cwiseInverse()));
  }
  ss.setPlanner(planner);
  ss.setup();
  // Iterations bound the search (deterministic); the time limit is a safety net.
  ob::IterationTerminationCondition iterations(static_cast<unsigned>(options.max_iterations));
  const ob::PlannerTerminationCondition ptc =
      ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(options.time_limit), iterations);
  const ob::PlannerStatus status = ss.solve(ptc);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    std::ostringstream msg;
    msg.precision(3);
    msg << options.planner << " found no collision-free motion within " << options.max_iterations
        << " iterations or " << options.time_limit << " s (" << status.asString() << ")";
    out.message = msg.str();
    out.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return out;
  }
  og::PathGeometric path = ss.getSolutionPath();
  og::PathSimplifier simplifier(si);
  simplifier.reduceVertices(path);
  simplifier.shortcutPath(path);
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.waypoints.push_back(detail::to_vector(path.getState(i), n));
  for (std::size_t i = 1; i < out.waypoints.size(); ++i) out.joint_length += (out.waypoints[i] - out.waypoints[i - 1]).norm();
  out.solved = true;
  out.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

void write_ompl_benchmark_log(const Cell& cell, FeasibilityChecker& checker, const std::vector<Eigen::VectorXd>& starts,
                              const std::vector<Eigen::VectorXd>& goals, const std::string& path, int runs,
                              double time_limit, std::uint64_t seed) {
  namespace og = ompl::geometric;
  const std::lock_guard<std::mutex> lock(detail::ompl_mutex());
  detail::seed_ompl(seed);
  const std::shared_ptr<og::SimpleSetup> setup = detail::make_setup(cell, checker, starts, goals, Holding{});
  const auto si = setup->getSpaceInformation();
  setup->getProblemDefinition()->setOptimizationObjective(
      std::make_shared<detail::TraversalTimeObjective>(si, cell.planner.velocity_limits.cwiseInverse()));
  ompl::tools::Benchmark benchmark(*setup, cell.name);
  benchmark.addPlanner(std::make_shared<og::RRTConnect>(si));
  benchmark.addPlanner(std::make_shared<og::RRTstar>(si));
  // Not BITstar: OMPL 1.5.2's benchmark thread that samples progress properties reads
  // BITstar's vertex set while BITstar builds it, and crashes (seen here).
  benchmark.addPlanner(std::make_shared<og::PRMstar>(si));
  ompl::tools::Benchmark::Request request;
  request.maxTime = time_limit;
  request.maxMem = 4096.0;
  request.runCount = static_cast<unsigned>(runs);
  request.displayProgress = false;
  request.saveConsoleOutput = false;  // it would write files of its own into the working folder
  benchmark.benchmark(request);
  const std::string tmp = path + ".tmp";
  if (!benchmark.saveResultsToFile(tmp.c_str()) || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write the OMPL benchmark log " + path);
  }
}

std::vector<SupportPoint> support_points_along(const Cell& cell, const std::vector<Eigen::VectorXd>& path,
                                               double spacing, double lambda_from, double lambda_to,
                                               const std::string& label_prefix) {
  struct Sample {
    Eigen::VectorXd q;
    double length;  ///< trace length from the start
  };
  std::vector<Sample> emitted;
  double length = 0, since = 0;
  constexpr int kSub = 64;  // sub-steps per segment to measure the trace
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    Eigen::Vector3d prev = tool_pose(cell.robot, cell.group, path[i]).translation();
    for (int s = 1; s <= kSub; ++s) {
      const double u = static_cast<double>(s) / kSub;
      const Eigen::VectorXd q = path[i] + u * (path[i + 1] - path[i]);
      const Eigen::Vector3d p = tool_pose(cell.robot, cell.group, q).translation();
      length += (p - prev).norm();
      since += (p - prev).norm();
      prev = p;
      const bool waypoint = s == kSub && i + 2 < path.size();  // an interior corner of the path
      if ((since >= spacing && !(i + 2 == path.size() && s == kSub)) || waypoint) {
        emitted.push_back({q, length});
        since = 0;
      }
    }
  }
  std::vector<SupportPoint> out;
  for (std::size_t i = 0; i < emitted.size(); ++i) {
    const Pose X = tool_pose(cell.robot, cell.group, emitted[i].q);
    SupportPoint sp;
    sp.lambda = lambda_from + (lambda_to - lambda_from) * (length > 0 ? emitted[i].length / length : 0.5);
    sp.point = task_point_of(cell.coordinates, cell.orientation, X);
    sp.target.p_WT = X.translation();
    if (cell.orientation != TaskOrientation::kNone) sp.target.R_WT = X.linear();  // exactly the trace's pose
    sp.curve = CurveKind::kTraced;
    sp.trace_q = emitted[i].q;
    sp.label = label_prefix + std::to_string(i + 1);
    out.push_back(std::move(sp));
  }
  return out;
}

namespace {

/// Each stretch between consecutive given points planned along its own curve; where that
/// is blocked, OMPL proposes one (K proposals, the fastest kept); then the assembled
/// curve is planned.
Plan plan_by_stretches(const Cell& cell, FeasibilityChecker* checker) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const double cpu0 = detail::process_cpu_ms();
  const std::vector<SupportPoint>& given = cell.support_points;
  std::vector<SupportPoint> assembled{given.front()};
  std::vector<StretchReport> stretches;
  double proposal_ms = 0, proposal_cpu_ms = 0;
  // The configuration the chain of stretches has reached at given[k]: each stretch
  // starts where the previous one ended, so a proposed curve follows the arm's branch.
  std::optional<Eigen::VectorXd> current = cell.start;
  for (std::size_t k = 0; k + 1 < given.size(); ++k) {
    StretchReport report;
    report.from = given[k].label;
    report.to = given[k + 1].label;
    Cell sub = cell;
    sub.support_points = {given[k], given[k + 1]};
    sub.start = current;
    sub.planner.selection = Selection::kProxy;  // only feasibility matters here: time one sequence
    // A straight curve that needs many inserted points to get past an obstacle is not
    // the curve to follow: after a few, OMPL proposes one.
    sub.planner.max_insertions = std::min(sub.planner.max_insertions, 4);
    const Plan direct = plan_cell(sub, checker);
    if (direct.status == PlanStatus::kUnreachable) return direct;
    if (direct.status == PlanStatus::kSuccess) {
      const int last = direct.graph.num_layers() - 1;
      current = Eigen::Map<const Eigen::VectorXd>(direct.graph.config(last, direct.path.sequence.back()), direct.graph.dof);
      report.length = (given[k + 1].target.p_WT - given[k].target.p_WT).norm();
      assembled.push_back(given[k + 1]);
      stretches.push_back(report);
      continue;
    }
    // The straight curve is blocked: ask OMPL, between the free configurations.
    std::vector<Eigen::VectorXd> starts, goals;
    for (int side : {0, 1}) {
      const SupportPointResult& p = direct.points[side == 0 ? 0 : direct.points.size() - 1];
      for (std::size_t j = 0; j < p.ik.configurations.size(); ++j) {
        if (!collision_free(p, j)) continue;
        (side == 0 ? starts : goals).push_back(p.ik.configurations[j].q);
      }
    }
    if (current && !starts.empty()) {
      // Start from the free configuration nearest to where the chain is.
      std::size_t best = 0;
      for (std::size_t j = 1; j < starts.size(); ++j) {
        if ((starts[j] - *current).squaredNorm() < (starts[best] - *current).squaredNorm()) best = j;
      }
      starts = {starts[best]};
    }
    if (starts.empty() || goals.empty()) return direct;  // its diagnosis names the blocked point
    // The part in the hand on this stretch, allowed to touch its support where the
    // stretch leaves the pick or reaches the place.
    Holding holding;
    holding.part = given[k].carrying;
    if (holding.part) {
      if (given[k].action == GripperAction::kGrasp) {
        for (const Eigen::VectorXd& q : starts) allow_support(*checker, q, holding);
      }
      if (given[k + 1].action == GripperAction::kRelease) {
        for (const Eigen::VectorXd& q : goals) allow_support(*checker, q, holding);
      }
    }
    // K proposals (planner.proposal.count), each from its own seed (the first from the
    // cell's, so one proposal is the single-proposal plan); with more than one, each
    // stretch curve is planned and timed, and the fastest collision-free one is kept
    // (ties: the lower index). One proposal is a lottery: the cycle time swings with the
    // seed; the fastest of several is what a programmer would keep.
    const int count = cell.planner.proposal.count;
    JointPathProposal proposal;
    std::vector<SupportPoint> pts;
    std::string message;
    double best_duration = std::numeric_limits<double>::infinity();
    report.proposals = count;
    report.proposed = true;
    report.planner = cell.planner.proposal.planner;
    // OMPL one proposal at a time (its seed is process-wide), then the proposals' stretch
    // plans concurrently, each on its own fork of the checker (results by index: the same
    // choice on any number of threads).
    std::vector<JointPathProposal> candidates(static_cast<std::size_t>(count));
    std::vector<std::vector<SupportPoint>> candidate_pts(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
      const std::uint64_t seed = i == 0 ? cell.planner.seed : derive_seed(cell.planner.seed, 0x50520000u + 1024u * k + static_cast<unsigned>(i));
      JointPathProposal& c = candidates[static_cast<std::size_t>(i)];
      const double cpu_before = detail::process_cpu_ms();  // OMPL runs alone here: the process's CPU is its
      c = propose_joint_path(cell, *checker, starts, goals, cell.planner.proposal, seed, holding);
      proposal_cpu_ms += detail::process_cpu_ms() - cpu_before;
      proposal_ms += c.planning_ms;
      report.planning_ms += c.planning_ms;
      if (!c.solved) {
        message = c.message;
        continue;
      }
      candidate_pts[static_cast<std::size_t>(i)] = support_points_along(cell, c.waypoints, cell.planner.proposal.support_spacing,
                                                                        given[k].lambda, given[k + 1].lambda,
                                                                        "C" + std::to_string(k + 1) + ".");
      for (SupportPoint& p : candidate_pts[static_cast<std::size_t>(i)]) p.carrying = given[k].carrying;
    }
    report.proposal_durations.assign(static_cast<std::size_t>(count), std::numeric_limits<double>::quiet_NaN());
    if (count == 1 && candidates[0].solved) report.proposal_durations[0] = 0;  // a single proposal is not timed on its own
    if (count > 1) {
      std::vector<std::unique_ptr<FeasibilityChecker>> forks;
      const int threads = std::min(worker_threads(cell.planner.threads), count);
      for (int w = 1; w < threads; ++w) {
        forks.push_back(checker->fork());
        if (!forks.back()) {
          forks.clear();
          break;
        }
      }
      parallel_for(static_cast<std::size_t>(count), static_cast<int>(forks.size()) + 1,
                   [&](std::size_t begin, std::size_t end, int worker) {
                     FeasibilityChecker* mine = worker == 0 ? checker : forks[static_cast<std::size_t>(worker - 1)].get();
                     for (std::size_t i = begin; i < end; ++i) {
                       if (!candidates[i].solved) continue;
                       Cell stretch = cell;
                       stretch.support_points = {given[k]};
                       stretch.support_points.back().trace_q = candidates[i].waypoints.front();
                       stretch.support_points.insert(stretch.support_points.end(), candidate_pts[i].begin(), candidate_pts[i].end());
                       stretch.support_points.push_back(given[k + 1]);
                       stretch.support_points.back().trace_q = candidates[i].waypoints.back();
                       stretch.start = candidates[i].waypoints.front();
                       // One timed sequence per proposal (ranks as the k-best do here, measured).
                       stretch.planner.selection = Selection::kProxy;
                       stretch.planner.threads = 1;  // the proposals are the parallel work
                       const Plan timed = plan_cell(stretch, mine);
                       if (timed.status == PlanStatus::kSuccess && timed.timing) report.proposal_durations[i] = timed.timing->duration;
                     }
                   });
      for (const auto& f : forks) checker->absorb(*f);
    }
    for (int i = 0; i < count; ++i) {
      const double duration = report.proposal_durations[static_cast<std::size_t>(i)];
      if (duration < best_duration) {  // NaN (not solved, not plannable) never wins
        best_duration = duration;
        report.chosen_proposal = i;
      }
    }
    if (best_duration < std::numeric_limits<double>::infinity()) {
      proposal = std::move(candidates[static_cast<std::size_t>(report.chosen_proposal)]);
      pts = std::move(candidate_pts[static_cast<std::size_t>(report.chosen_proposal)]);
    }
    if (!proposal.solved) {
      Plan failed = direct;
      failed.status = PlanStatus::kNoSequence;
      failed.diagnosis.push_back("the straight curve from " + report.from + " to " + report.to + " is blocked and " +
                                 (message.empty() ? std::string("no proposed curve could be planned and timed") : message));
      stretches.push_back(report);
      failed.stretches = stretches;
      return failed;
    }
    report.support_points = static_cast<int>(pts.size());
    report.joint_length = proposal.joint_length;
    Eigen::Vector3d prev = given[k].target.p_WT;
    for (const SupportPoint& p : pts) {
      report.length += (p.target.p_WT - prev).norm();
      prev = p.target.p_WT;
    }
    report.length += (given[k + 1].target.p_WT - prev).norm();
    assembled.back().trace_q = proposal.waypoints.front();  // the stretch's ends on the trace
    assembled.insert(assembled.end(), pts.begin(), pts.end());
    assembled.push_back(given[k + 1]);
    assembled.back().trace_q = proposal.waypoints.back();
    stretches.push_back(report);
    current = proposal.waypoints.back();
  }
  Cell final_cell = cell;
  final_cell.support_points = assembled;
  const double before_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const double before_cpu_ms = detail::process_cpu_ms() - cpu0;
  Plan plan = plan_cell(final_cell, checker);
  plan.stretches = stretches;
  plan.timings.insert(plan.timings.begin(), {"proposal", proposal_ms, proposal_cpu_ms});
  plan.timings.insert(plan.timings.begin() + 1, {"stretch_checks", before_ms - proposal_ms, before_cpu_ms - proposal_cpu_ms});
  plan.timings.back().ms += before_ms;  // total
  plan.timings.back().cpu_ms += before_cpu_ms;
  return plan;
}

}  // namespace

Plan plan_task(const Cell& cell, FeasibilityChecker* checker) {
  if (!checker || cell.support_points.size() < 2) return plan_cell(cell, checker);
  if (cell.pick_and_place) return plan_by_stretches(cell, checker);
  // A point curve is planned as given; only when no collision-free sequence follows it
  // (an obstacle across a stretch, which inserted points cannot pass) are its blocked
  // stretches handed to the proposals, between the given points, which are kept.
  Plan whole = plan_cell(cell, checker);
  if (whole.status != PlanStatus::kNoSequence) return whole;
  Plan detour = plan_by_stretches(cell, checker);
  if (detour.status == PlanStatus::kSuccess) {
    std::string blocked;
    for (const StretchReport& r : detour.stretches) {
      if (r.proposed) blocked += (blocked.empty() ? "" : ", ") + r.from + " -> " + r.to;
    }
    detour.warnings.push_back("the given curve is blocked between " + blocked + ": OMPL proposed the detour");
    return detour;
  }
  // Neither: the given curve's diagnosis, then what the detour found.
  whole.diagnosis.insert(whole.diagnosis.end(), detour.diagnosis.begin(), detour.diagnosis.end());
  whole.stretches = detour.stretches;
  return whole;
}

}  // namespace cellplan
