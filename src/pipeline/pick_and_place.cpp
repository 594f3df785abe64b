// The pick-and-place flow above core, collision and curves: each stretch between given
// poses planned along its own curve, OMPL's proposals where it is blocked (several,
// timed, the fastest kept), then the assembled curve planned by plan_cell.
#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cellplan/detail/cpu_clock.h"
#include "cellplan/holding.h"
#include "cellplan/joint_roadmap.h"
#include "cellplan/parallel.h"
#include "cellplan/pipeline.h"
#include "cellplan/resource_limits.h"
#include "cellplan/random.h"
#include "cellplan/support_curve_proposal.h"

namespace cellplan {

namespace {

/// Proposals are timed only when their relaxed τ is at most this times the least one's.
constexpr double kTimedTauRatio = 1.5;
/// m: the relaxed proposals keep this far off the obstacles (relax_joint_path).
constexpr double kRelaxMargin = 0.01;

/// The chain of stretches between consecutive given points: where it has reached, and the
/// curve assembled so far.
struct StretchChain {
  const PlanningProblem& problem;  // the task's run: its options, points and start
  const Cell& cell;
  FeasibilityChecker* checker;
  const std::vector<SupportPoint>& given;
  std::vector<SupportPoint> assembled;
  std::vector<StretchReport> stretches;
  double proposal_ms = 0, proposal_cpu_ms = 0;
  // The configuration the chain of stretches has reached at given[k]: each stretch
  // starts where the previous one ended, so a proposed curve follows the arm's branch.
  std::optional<Eigen::VectorXd> current;
  // The given point before given[k] and the configuration there, when the stretch to
  // given[k] followed the given curve: the proposals are timed with it (see below).
  std::optional<Eigen::VectorXd> previous_q;
  std::optional<SupportPoint> previous_point;

  StretchChain(const PlanningProblem& p, FeasibilityChecker* ch)
      : problem(p), cell(p.cell), checker(ch), given(p.support_points), assembled{p.support_points.front()}, current(p.start) {}

  /// The stretch from given[k] along its own (straight) curve.
  Plan plan_direct(std::size_t k) const {
    PlanningProblem sub(cell, {given[k], given[k + 1]}, current);
    sub.planner = problem.planner;
    sub.planner.selection = Selection::kProxy;  // only feasibility matters here: time one sequence
    sub.planner.report_approaches = false;
    // A straight curve that needs many inserted points to get past an obstacle is not
    // the curve to follow: after a few, OMPL proposes one.
    sub.planner.max_insertions = std::min(sub.planner.max_insertions, 4);
    return plan_cell(sub, checker);
  }

  void follow_given(std::size_t k, const Plan& direct, StretchReport& report) {
    const int last = direct.graph.num_layers() - 1;
    previous_q = current;
    previous_point = given[k];
    current = Eigen::Map<const Eigen::VectorXd>(direct.graph.config(last, direct.path.sequence.back()), direct.graph.dof);
    report.length = (given[k + 1].target.p_WT - given[k].target.p_WT).norm();
    assembled.push_back(given[k + 1]);
    stretches.push_back(report);
  }

  /// The proposals' ends: the collision-free configurations at both ends of the blocked
  /// stretch, the start the one nearest to where the chain is. False: one end has none.
  bool proposal_ends(const Plan& direct, std::vector<Eigen::VectorXd>& starts, std::vector<Eigen::VectorXd>& goals) const {
    for (int side : {0, 1}) {
      const SupportPointResult& p = direct.points[side == 0 ? 0 : direct.points.size() - 1];
      for (std::size_t j = 0; j < p.ik.configurations.size(); ++j) {
        if (!collision_free(p, j)) continue;
        (side == 0 ? starts : goals).push_back(p.ik.configurations[j].q);
      }
    }
    // The proposals join every start to every goal: beyond kMaxProposalEnds of either
    // (a finely sampled free tool axis gives 10⁴), an evenly spaced subset in ELMO's order.
    for (std::vector<Eigen::VectorXd>* ends : {&starts, &goals}) {
      if (ends->size() <= static_cast<std::size_t>(kMaxProposalEnds)) continue;
      std::vector<Eigen::VectorXd> kept;
      for (int i = 0; i < kMaxProposalEnds; ++i) kept.push_back((*ends)[i * ends->size() / static_cast<std::size_t>(kMaxProposalEnds)]);
      *ends = std::move(kept);
    }
    if (current && !starts.empty()) {
      // Start from the free configuration nearest to where the chain is.
      std::size_t best = 0;
      for (std::size_t j = 1; j < starts.size(); ++j) {
        if ((starts[j] - *current).squaredNorm() < (starts[best] - *current).squaredNorm()) best = j;
      }
      starts = {starts[best]};
    }
    return !starts.empty() && !goals.empty();
  }

  /// The part in the hand on stretch k, allowed to touch its support where the stretch
  /// leaves the pick or reaches the place.
  Holding holding(std::size_t k, const std::vector<Eigen::VectorXd>& starts, const std::vector<Eigen::VectorXd>& goals) const {
    Holding h;
    h.part = given[k].carrying;
    if (h.part) {
      if (given[k].action == GripperAction::kGrasp) {
        for (const Eigen::VectorXd& q : starts) allow_support(*checker, q, h);
      }
      if (given[k + 1].action == GripperAction::kRelease) {
        for (const Eigen::VectorXd& q : goals) allow_support(*checker, q, h);
      }
    }
    return h;
  }

  /// Stretch k along the chosen proposal: its support points join the assembled curve.
  void take_proposal(std::size_t k, const JointPathProposal& proposal, const std::vector<SupportPoint>& pts,
                     StretchReport& report) {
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
    previous_q.reset();  // the stretch to given[k + 1] was proposed
    previous_point.reset();
  }

  /// A plan of `direct`'s points that says why the stretch could not be passed.
  Plan blocked(const Plan& direct, StretchReport& report, const std::string& message) {
    Plan failed = direct;
    failed.status = PlanStatus::kNoSequence;
    failed.diagnosis.push_back("the straight curve from " + report.from + " to " + report.to + " is blocked and " +
                               (message.empty() ? std::string("no proposed curve could be planned and timed") : message));
    stretches.push_back(report);
    failed.stretches = stretches;
    return failed;
  }
};

/// The proposals for one blocked stretch k: K from OMPL (planner.proposal.count), each
/// from its own seed (the first from the cell's, so one proposal is the single-proposal
/// plan), and with more than one, the deterministic roadmap's (joint_roadmap.h) last: the
/// same for every seed, so every seed's plan is at least as fast as its. Each is relaxed,
/// given support points and, with more than one, timed; the fastest collision-free one is
/// kept (ties: the lower index). One proposal is a lottery: the cycle time swings with
/// the seed; the fastest of several is what a programmer would keep.
class StretchProposals {
 public:
  StretchProposals(StretchChain& chain, std::size_t k, std::vector<Eigen::VectorXd> starts,
                   std::vector<Eigen::VectorXd> goals, const Holding& holding)
      : chain_(chain), cell_(chain.cell), options_(chain.problem.planner), given_(chain.given), k_(k), starts_(std::move(starts)),
        goals_(std::move(goals)), holding_(holding) {
    ompl_count_ = options_.proposal.count;
    roadmap_ = ompl_count_ > 1 && options_.proposal.roadmap_points > 0;
    ro_.points = options_.proposal.roadmap_points;
    ro_.alternatives = options_.proposal.roadmap_alternatives;
    count_ = ompl_count_ + (roadmap_ ? ro_.alternatives : 0);
    candidates_.resize(static_cast<std::size_t>(count_));
    candidate_pts_.resize(static_cast<std::size_t>(count_));
  }

  /// OMPL one proposal at a time (its seed is process-wide), then the roadmap's.
  void propose(StretchReport& report) {
    report.proposals = ompl_count_;
    report.roadmap = roadmap_;
    report.proposed = true;
    report.planner = options_.proposal.planner;
    for (int i = 0; i < ompl_count_; ++i) {
      const std::uint64_t seed = i == 0 ? options_.seed : derive_seed(options_.seed, seed_stream::proposal(k_, i));
      check_time_budget(options_, "proposals");
      JointPathProposal& c = candidates_[static_cast<std::size_t>(i)];
      const double cpu_before = detail::process_cpu_ms();  // OMPL runs alone here: the process's CPU is its
      c = propose_joint_path(cell_, *chain_.checker, starts_, goals_, options_.proposal, seed, holding_);
      chain_.proposal_cpu_ms += detail::process_cpu_ms() - cpu_before;
      chain_.proposal_ms += c.planning_ms;
      report.planning_ms += c.planning_ms;
      if (!c.solved) message_ = c.message;
    }
    if (!roadmap_) return;
    const double cpu_before = detail::process_cpu_ms();
    std::vector<JointPathProposal> paths = roadmap_joint_paths(cell_, *chain_.checker, starts_, goals_, ro_, holding_);
    chain_.proposal_cpu_ms += detail::process_cpu_ms() - cpu_before;
    for (std::size_t g = 0; g < paths.size(); ++g) {
      chain_.proposal_ms += paths[g].planning_ms;
      report.planning_ms += paths[g].planning_ms;
      if (!paths[g].solved && message_.empty()) message_ = paths[g].message;
      candidates_[static_cast<std::size_t>(ompl_count_) + g] = std::move(paths[g]);
    }
  }

  /// Relaxes and times the proposals concurrently, each on its own fork of the checker
  /// (results by index: the same choice on any number of threads), and picks the fastest.
  /// False: none could be planned and timed.
  bool choose(StretchReport& report, JointPathProposal& proposal, std::vector<SupportPoint>& pts) {
    report.proposal_durations.assign(static_cast<std::size_t>(count_), std::numeric_limits<double>::quiet_NaN());
    FeasibilityChecker* checker = chain_.checker;
    const int threads = std::min(worker_threads(options_.threads), count_);
    for (int w = 1; w < threads; ++w) {
      forks_.push_back(checker->fork());
      if (!forks_.back()) {
        forks_.clear();
        break;
      }
    }
    if (count_ == 1) {
      to_support_points(0, *checker);
      if (candidates_[0].solved) report.proposal_durations[0] = 0;  // a single proposal is not timed on its own
    } else {
      time_proposals(report);
    }
    for (const auto& f : forks_) checker->absorb(*f);
    double best_duration = std::numeric_limits<double>::infinity();
    for (int i = 0; i < count_; ++i) {
      const double duration = report.proposal_durations[static_cast<std::size_t>(i)];
      if (duration < best_duration) {  // NaN (not solved, not plannable) never wins
        best_duration = duration;
        report.chosen_proposal = i;
      }
    }
    if (best_duration < std::numeric_limits<double>::infinity()) {
      proposal = std::move(candidates_[static_cast<std::size_t>(report.chosen_proposal)]);
      pts = std::move(candidate_pts_[static_cast<std::size_t>(report.chosen_proposal)]);
    }
    return proposal.solved;
  }

  const std::string& message() const { return message_; }

 private:
  /// Proposal i pulled like a string, then taut for τ (relax_joint_path), and its
  /// support points.
  void to_support_points(std::size_t i, FeasibilityChecker& mine) {
    const ProposalOptions& po = options_.proposal;
    JointPathProposal& c = candidates_[i];
    if (!c.solved) return;
    c.waypoints = relax_joint_path(mine, pull_joint_path(mine, c.waypoints, holding_), inv_v(), po.relax_piece,
                                   po.relax_sweeps, kRelaxMargin, holding_);
    c.joint_length = 0;
    for (std::size_t j = 1; j < c.waypoints.size(); ++j) c.joint_length += (c.waypoints[j] - c.waypoints[j - 1]).norm();
    candidate_pts_[i] = support_points_along(cell_, c.waypoints, po.support_spacing, given_[k_].lambda, given_[k_ + 1].lambda,
                                             "C" + std::to_string(k_ + 1) + ".");
    for (SupportPoint& p : candidate_pts_[i]) p.carrying = given_[k_].carrying;
  }

  Eigen::VectorXd inv_v() const { return options_.velocity_limits.cwiseInverse(); }

  /// Proposal i timed with its neighbours: the given point before (where the stretch to
  /// given[k] followed C) and the next given point. The motion does not stop at given[k]
  /// and given[k + 1], and how fast it passes them depends on the proposal (measured: as
  /// much of the cycle time's spread over seeds as the stretch's own duration). NaN: not
  /// plannable.
  double timed_duration(std::size_t i, FeasibilityChecker& mine, bool with_neighbours) const {
    const bool before = has_before(), after = k_ + 2 < given_.size();
    PlanningProblem stretch(cell_, {}, std::nullopt);
    stretch.planner = options_;
    if (with_neighbours && before) stretch.support_points.push_back(*chain_.previous_point);
    stretch.support_points.push_back(given_[k_]);
    stretch.support_points.back().trace_q = candidates_[i].waypoints.front();
    stretch.support_points.insert(stretch.support_points.end(), candidate_pts_[i].begin(), candidate_pts_[i].end());
    stretch.support_points.push_back(given_[k_ + 1]);
    stretch.support_points.back().trace_q = candidates_[i].waypoints.back();
    if (with_neighbours && after) stretch.support_points.push_back(given_[k_ + 2]);
    stretch.start = with_neighbours && before ? *chain_.previous_q : candidates_[i].waypoints.front();
    // One timed sequence per proposal (ranks as the k-best do here, measured).
    stretch.planner.selection = Selection::kProxy;
    stretch.planner.threads = 1;  // the proposals are the parallel work
    stretch.planner.report_approaches = false;
    const Plan timed = plan_cell(stretch, &mine);
    return timed.status == PlanStatus::kSuccess && timed.timing ? timed.timing->duration
                                                                : std::numeric_limits<double>::quiet_NaN();
  }

  bool has_before() const { return chain_.previous_point.has_value() && chain_.previous_q.has_value(); }

  void on_workers(const std::function<void(std::size_t, FeasibilityChecker&)>& work) {
    parallel_for(static_cast<std::size_t>(count_), static_cast<int>(forks_.size()) + 1,
                 [&](std::size_t begin, std::size_t end, int worker) {
                   FeasibilityChecker* mine = worker == 0 ? chain_.checker : forks_[static_cast<std::size_t>(worker - 1)].get();
                   for (std::size_t i = begin; i < end; ++i) work(i, *mine);
                 });
  }

  /// Several proposals: relaxed, then the promising ones timed with their neighbours
  /// (alone when none can be planned with them: the next stretch blocked, say).
  void time_proposals(StretchReport& report) {
    const bool neighbours = has_before() || k_ + 2 < given_.size();
    on_workers([&](std::size_t i, FeasibilityChecker& mine) { to_support_points(i, mine); });
    // Only the proposals whose relaxed τ is within kTimedTauRatio of the least are timed:
    // a way round that much longer never won (measured, docs/proposals.md), and timing
    // is the costly part. τ is the same on any thread count, so is the choice.
    const Eigen::VectorXd iv = inv_v();
    std::vector<double> tau(static_cast<std::size_t>(count_), HUGE_VAL);
    for (int i = 0; i < count_; ++i) {
      if (candidates_[static_cast<std::size_t>(i)].solved) tau[static_cast<std::size_t>(i)] = traversal_time(candidates_[static_cast<std::size_t>(i)].waypoints, iv);
    }
    const double tau_cut = kTimedTauRatio * *std::min_element(tau.begin(), tau.end());
    for (int i = 0; i < count_; ++i) {
      if (tau[static_cast<std::size_t>(i)] > tau_cut) candidates_[static_cast<std::size_t>(i)].solved = false;
    }
    on_workers([&](std::size_t i, FeasibilityChecker& mine) {
      if (candidates_[i].solved) report.proposal_durations[i] = timed_duration(i, mine, neighbours);
    });
    const bool none = std::none_of(report.proposal_durations.begin(), report.proposal_durations.end(),
                                   [](double d) { return std::isfinite(d); });
    if (neighbours && none) {
      on_workers([&](std::size_t i, FeasibilityChecker& mine) {
        if (candidates_[i].solved) report.proposal_durations[i] = timed_duration(i, mine, false);
      });
    }
  }

  StretchChain& chain_;
  const Cell& cell_;
  const PlannerOptions& options_;  // the task's run's
  const std::vector<SupportPoint>& given_;
  const std::size_t k_;
  const std::vector<Eigen::VectorXd> starts_, goals_;
  const Holding holding_;
  int ompl_count_ = 0, count_ = 0;
  bool roadmap_ = false;
  RoadmapOptions ro_;
  std::vector<JointPathProposal> candidates_;
  std::vector<std::vector<SupportPoint>> candidate_pts_;
  std::vector<std::unique_ptr<FeasibilityChecker>> forks_;
  std::string message_;
};

/// Each stretch between consecutive given points planned along its own curve; where that
/// is blocked, OMPL proposes one (K proposals, the fastest kept); then the assembled
/// curve is planned.
Plan plan_by_stretches(const PlanningProblem& problem, FeasibilityChecker* checker) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const double cpu0 = detail::process_cpu_ms();
  StretchChain chain(problem, checker);
  const std::vector<SupportPoint>& given = problem.support_points;
  for (std::size_t k = 0; k + 1 < given.size(); ++k) {
    StretchReport report;
    report.from = given[k].label;
    report.to = given[k + 1].label;
    check_time_budget(problem.planner, "stretches");
    const Plan direct = chain.plan_direct(k);
    if (direct.status == PlanStatus::kUnreachable) return direct;
    if (direct.status == PlanStatus::kSuccess) {
      chain.follow_given(k, direct, report);
      continue;
    }
    // The straight curve is blocked: ask OMPL, between the free configurations.
    std::vector<Eigen::VectorXd> starts, goals;
    if (!chain.proposal_ends(direct, starts, goals)) return direct;  // its diagnosis names the blocked point
    const Holding holding = chain.holding(k, starts, goals);
    StretchProposals proposals(chain, k, std::move(starts), std::move(goals), holding);
    proposals.propose(report);
    JointPathProposal proposal;
    std::vector<SupportPoint> pts;
    if (!proposals.choose(report, proposal, pts)) return chain.blocked(direct, report, proposals.message());
    chain.take_proposal(k, proposal, pts, report);
  }
  PlanningProblem assembled(problem.cell, chain.assembled, problem.start);
  assembled.planner = problem.planner;
  const double before_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  const double before_cpu_ms = detail::process_cpu_ms() - cpu0;
  Plan plan = plan_cell(assembled, checker);
  plan.stretches = chain.stretches;
  plan.timings.insert(plan.timings.begin(), {"proposal", chain.proposal_ms, chain.proposal_cpu_ms});
  plan.timings.insert(plan.timings.begin() + 1, {"stretch_checks", before_ms - chain.proposal_ms, before_cpu_ms - chain.proposal_cpu_ms});
  plan.timings.back().ms += before_ms;  // total
  plan.timings.back().cpu_ms += before_cpu_ms;
  return plan;
}

}  // namespace

Plan plan_task(const Cell& cell, FeasibilityChecker* checker) { return plan_task(PlanningProblem(cell), checker); }

Plan plan_task(const PlanningProblem& problem, FeasibilityChecker* checker) {
  if (!checker || problem.support_points.size() < 2) return plan_cell(problem, checker);
  if (problem.cell.pick_and_place) return plan_by_stretches(problem, checker);
  // A point curve is planned as given; only when no collision-free sequence follows it
  // (an obstacle across a stretch, which inserted points cannot pass) are its blocked
  // stretches handed to the proposals, between the given points, which are kept.
  Plan whole = plan_cell(problem, checker);
  if (whole.status != PlanStatus::kNoSequence) return whole;
  Plan detour = plan_by_stretches(problem, checker);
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
