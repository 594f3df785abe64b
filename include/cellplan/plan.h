// What planning a cell produces: plain records, written by the stages and read by the
// outputs (plan.json, trajectory.csv, the report, check).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/configuration_graph.h"
#include "cellplan/feasibility.h"
#include "cellplan/ik_all_solutions.h"
#include "cellplan/support_points.h"
#include "cellplan/timing.h"

namespace cellplan {

/// kLimitsExceeded: a motion was timed, but it would break a limit (or hold a number that
/// is not finite), so it is not delivered.
enum class PlanStatus { kSuccess, kUnreachable, kNoSequence, kLimitsExceeded, kTimeBudgetExceeded };
const char* to_string(PlanStatus status);

struct SupportPointResult {
  SupportPoint point;
  IkResult ik;
  std::optional<ReachabilityDiagnosis> diagnosis;  ///< set when ik found nothing
  /// Per configuration: collision with the clearance margin (empty without checker).
  std::vector<ContactReport> contacts;
};

/// Configuration j of the point keeps the clearance (true when nothing was checked).
inline bool collision_free(const SupportPointResult& p, std::size_t j) {
  return j >= p.contacts.size() || !p.contacts[j].collision;
}

/// How many of the point's configurations keep the clearance.
inline int collision_free_count(const SupportPointResult& p) {
  int n = 0;
  for (std::size_t j = 0; j < p.ik.configurations.size(); ++j) n += collision_free(p, j) ? 1 : 0;
  return n;
}

/// What is known of an elementary motion of Γ_L.
enum class EdgeState : std::uint8_t { kUnchecked, kFree, kBlocked };

/// An elementary motion found infeasible.
struct BlockedEdge {
  int k = 0, j = 0, m = 0;  ///< [(k, j), (k+1, m)]
  double s = 0.0;           ///< where along the motion
  ContactReport contact;
};

/// Where the planned motion departs from C.
struct DeviationReport {
  double position = 0.0;     ///< m, largest distance of the guided point from C
  double orientation = 0.0;  ///< rad, largest orientation error
};

/// A pair's closest approach along the planned motion, at time t (s).
struct ClosestApproach {
  ContactReport contact;
  double time = 0.0;
};

/// Keeps, per pair, the closest of `more` and `into`; then orders by the margin left
/// (distance − the pair's clearance), smallest first.
void merge_approaches(std::vector<ClosestApproach>& into, const std::vector<ClosestApproach>& more);

struct CollisionSummary {
  bool checked = false;
  double clearance = 0.0;
  long long node_checks = 0;
  long long edge_checks = 0;       ///< elementary motions checked
  long long edges_in_graph = 0;    ///< what eager checking of the last graph would check
  long long path_checks = 0;       ///< stretches of the delivered motion checked
  long long distance_queries = 0;
  int infeasible_nodes = 0;
  std::vector<BlockedEdge> blocked_edges;  ///< of the last graph
  ContactReport min_clearance;     ///< closest approach along the planned motion
  double min_clearance_time = 0.0;
  double self_clearance = 0.0;     ///< m, between links
  /// The pairs closest to their clearance along the planned motion (at most
  /// kReportedApproaches), least margin first: what check lists and warns of.
  std::vector<ClosestApproach> closest_approaches;
  /// What the search measured on: "hulls" (meshes as the convex hulls that contain them;
  /// the clearances above are measured on the meshes) or "mesh".
  std::string geometry = "mesh";
  int hull_meshes = 0;            ///< meshes the search measured as hulls
  int hulls = 0;                  ///< their hulls
  long long hull_triangles = 0;   ///< the triangles those hulls stand for
  double max_hull_excess = 0.0;   ///< m, the largest excess of a hull over its part
  int hulls_cached = 0;           ///< meshes whose hulls came from the disk cache
  /// Why the search ended on the meshes though it began on hulls ("" when it did not).
  std::string geometry_note;
};

inline constexpr std::size_t kReportedApproaches = 5;

/// Where a candidate sequence comes from.
enum class CandidateKind {
  kMinPath,            ///< MINPATH's optimum (proxy selection)
  kKBest,              ///< the rank-th best sequence of Γ_L by τ/ρ
  kPureConfiguration,  ///< configuration `rank` at every point (the paper's comparison)
};

/// A sequence evaluated by the timing (the chosen one and its alternatives).
struct CandidateTiming {
  std::vector<int> sequence;
  CandidateKind kind = CandidateKind::kKBest;
  int rank = 1;             ///< k-best rank or configuration number (1-based)
  /// false: timed for the comparison only — it violates task.start, or its duration was
  /// not below the best one already found — so its edges were not collision-checked.
  bool edges_checked = true;
  double path_cost = 0.0;   ///< Σ τ or Σ ρ
  double time_scale_duration = 0.0;  ///< T of (3.1)
  double duration = 0.0;    ///< after timing
  int stretch_iterations = 0;        ///< SOTOS
  bool respects_start = true;  ///< false: violates task.start (reported, never chosen)
  double gain = 0.0;        ///< (T_this − T_chosen) / T_chosen
};
/// "k-best #2", "pure configuration 1", "minpath", with the reason its edges were not
/// checked when they were not.
std::string describe(const CandidateTiming& candidate, bool collision_checked);

/// A drive torque above its effort limit.
struct TorqueExceedance {
  int joint = 0;
  double time = 0.0;      ///< of the largest exceedance
  double torque = 0.0;
  double limit = 0.0;
};

/// The timed motion with its dynamics, at the output samples.
struct TrajectorySamples {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, qd, qdd;
  std::vector<Eigen::VectorXd> torque;  ///< drive moments M^s (= joint torques for direct drives)
  std::vector<Eigen::VectorXd> power;   ///< joint torque · q̇, W
};

struct DynamicsSummary {
  Eigen::VectorXd peak_torque;        ///< max |τ_a| (joint side) on the dense grid
  std::vector<double> peak_time;
  Eigen::VectorXd peak_drive_moment;  ///< max |M^s|
  Eigen::VectorXd peak_power;
  std::vector<TorqueExceedance> exceedances;
};

/// One stretch of C between consecutive given poses (pick-and-place tasks).
struct StretchReport {
  std::string from, to;
  bool proposed = false;     ///< false: the given (straight) curve was used
  std::string planner;       ///< OMPL planner, when proposed
  double planning_ms = 0.0;  ///< the proposal's planning time
  double length = 0.0;       ///< m, of the guided point's path on this stretch's curve
  int support_points = 0;    ///< proposed points
  double joint_length = 0.0; ///< Σ |Δq| of OMPL's simplified path
  int proposals = 0;          ///< OMPL's proposals made (planner.proposal.count)
  bool roadmap = false;       ///< one more, last, from the deterministic roadmap
  int chosen_proposal = 0;    ///< the one kept: the fastest (index `proposals`: the roadmap's)
  /// Per proposal the stretch's timed duration (s; NaN: not solved or not plannable;
  /// 0 with a single proposal, which is not timed on its own).
  std::vector<double> proposal_durations;
};

struct StageTiming {
  std::string stage;
  double ms = 0.0;      ///< wall clock
  double cpu_ms = 0.0;  ///< CPU time of the process meanwhile, all threads (detail/cpu_clock.h)
};

struct Plan {
  PlanStatus status = PlanStatus::kSuccess;
  std::vector<SupportPointResult> points;
  ConfigurationGraph graph;
  std::optional<int> start_index;   ///< fixed start configuration in layer 0
  MinPathResult minpath;             ///< MINPATH's τ/ρ optimum (the paper's result)
  MinPathResult path;                ///< the planned sequence (timed selection or minpath)
  std::vector<CandidateTiming> candidates;  ///< sequences evaluated by the timing
  int chosen_candidate = -1;
  int candidates_pruned = 0;  ///< k-best sequences whose (3.1) time ≥ the best duration
  std::optional<TimingResult> timing;  ///< the planned sequence, timed
  TrajectorySamples samples;
  DynamicsSummary dynamics;
  CollisionSummary collision;
  std::vector<EdgeState> edge_state;       ///< per edge of the last graph
  std::vector<DeviationReport> deviation;  ///< per planned elementary motion (k → k+1)
  DeviationReport trajectory_deviation;    ///< of the delivered motion
  int insertions = 0;
  std::vector<StretchReport> stretches;  ///< pick-and-place tasks: per stretch
  std::vector<std::string> warnings;   ///< torque exceedances, merged knots, ...
  std::vector<std::string> diagnosis;  ///< readable reasons when status != kSuccess
  std::vector<StageTiming> timings;    ///< per stage, then "total"
};

}  // namespace cellplan
