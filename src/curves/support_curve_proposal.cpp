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
#include <fstream>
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
#include <ompl/config.h>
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
  if (options.timed_shortcuts > 0) {
    // The timing follows the traversal time more closely than the joint-space length:
    // shortcut again with τ as the cost (a fixed number of attempts, so deterministic for
    // the seed), then drop the vertices that became redundant.
    const auto tau = std::make_shared<detail::TraversalTimeObjective>(si, cell.planner.velocity_limits.cwiseInverse());
    og::PathSimplifier timed(si, pdef->getGoal(), tau);
    const auto attempts = static_cast<unsigned>(options.timed_shortcuts);
    timed.shortcutPath(path, attempts, std::max(1u, attempts / 4));
    timed.reduceVertices(path);
  }
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.waypoints.push_back(detail::to_vector(path.getState(i), n));
  for (std::size_t i = 1; i < out.waypoints.size(); ++i) out.joint_length += (out.waypoints[i] - out.waypoints[i - 1]).norm();
  out.solved = true;
  out.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return out;
}

namespace {
double segment_time(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& inv_v) {
  return (b - a).cwiseAbs().cwiseProduct(inv_v).maxCoeff();
}
}  // namespace

double traversal_time(const std::vector<Eigen::VectorXd>& path, const Eigen::VectorXd& inv_v) {
  double t = 0;
  for (std::size_t i = 1; i < path.size(); ++i) t += segment_time(path[i - 1], path[i], inv_v);
  return t;
}

std::vector<Eigen::VectorXd> pull_joint_path(FeasibilityChecker& checker, const std::vector<Eigen::VectorXd>& path,
                                             const Holding& holding) {
  if (path.size() < 3) return path;
  std::vector<Eigen::VectorXd> out{path.front()};
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    if (!checker.check_motion(out.back(), path[i + 1], holding).feasible) out.push_back(path[i]);
  }
  out.push_back(path.back());
  return out;
}

std::vector<Eigen::VectorXd> relax_joint_path(FeasibilityChecker& checker, std::vector<Eigen::VectorXd> path,
                                              const Eigen::VectorXd& inv_v, double piece, int sweeps, double margin,
                                              const Holding& holding) {
  if (path.size() < 2 || sweeps <= 0 || !(piece > 0)) return path;
  // A move is kept only when both its motions stay `margin` off every obstacle: a path
  // grazing them is slow to prove free (conservative advancement's steps shrink with
  // the distance), and the timed motion leaves the path by up to max_deviation anyway.
  const auto clear = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const MotionReport r = checker.check_motion(a, b, holding);
    return r.feasible && r.contact.distance >= margin;
  };
  constexpr double kTiny = 1e-9;  // rad: a move smaller than this is no move
  constexpr int kRounds = 3;
  for (int round = 0; round < kRounds; ++round) {
    // Pieces of at most `piece`: the points that can slide.
    std::vector<Eigen::VectorXd> w{path.front()};
    for (std::size_t i = 1; i < path.size(); ++i) {
      const int cuts = std::max(1, static_cast<int>(std::ceil(segment_time(path[i - 1], path[i], inv_v) / piece)));
      for (int c = 1; c < cuts; ++c) w.push_back(path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(c) / cuts));
      w.push_back(path[i]);  // exactly: the ends and OMPL's corners are not rounded
    }
    const double start_tau = traversal_time(w, inv_v);
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      bool moved = false;
      for (std::size_t i = 1; i + 1 < w.size(); ++i) {
        const Eigen::VectorXd step = 0.5 * (w[i - 1] + w[i + 1]) - w[i];
        if (step.cwiseAbs().maxCoeff() < kTiny) continue;
        const double before = segment_time(w[i - 1], w[i], inv_v) + segment_time(w[i], w[i + 1], inv_v);
        for (const double fraction : {1.0, 0.5, 0.25}) {
          const Eigen::VectorXd q = w[i] + fraction * step;
          if (segment_time(w[i - 1], q, inv_v) + segment_time(q, w[i + 1], inv_v) > before + kTiny) continue;
          if (!clear(w[i - 1], q) || !clear(q, w[i + 1])) continue;
          w[i] = q;
          moved = true;
          break;
        }
      }
      if (!moved) break;
    }
    path = pull_joint_path(checker, w, holding);
    if (traversal_time(path, inv_v) > start_tau - 1e-3) break;  // converged
  }
  return path;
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
  // Debian's OMPL 1.5.2 defines OMPL_VERSION as "": the log's first line would read
  // "OMPL version " and Planner Arena could not tell the version. It is written here from
  // the version numbers the headers do give.
  std::ostringstream log;
  benchmark.saveResultsToStream(log);
  std::string text = log.str();
  const std::string blank = "OMPL version \n";
  if (text.compare(0, blank.size(), blank) == 0) {
    text.replace(0, blank.size(), "OMPL version " + std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) +
                                      "." + std::to_string(OMPL_PATCH_VERSION) + "\n");
  }
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write the OMPL benchmark log " + path);
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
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

}  // namespace cellplan
