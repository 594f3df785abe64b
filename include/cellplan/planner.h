// The pipeline of a cell: ELMO at every support point, then MINPATH.
// Plain data in (Cell), plain data out (Plan); the CLI and the outputs only
// read a Plan.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/configuration_graph.h"
#include "cellplan/dynamics.h"
#include "cellplan/feasibility.h"
#include "cellplan/ik_all_solutions.h"
#include "cellplan/robot_model.h"
#include "cellplan/support_points.h"
#include "cellplan/time_scaling.h"

namespace cellplan {

/// An object of the environment (tray, obstacle, fixture).
struct WorldObject {
  std::string name;
  Geometry geometry;
  Pose X_WO = Pose::Identity();
  int source_line = 0;
};

/// Which sequence is planned: MINPATH's τ/ρ optimum (the paper), or the fastest
/// after SOTOS among the k best of Γ_L and the pure configuration sequences.
enum class Selection { kTimed, kProxy };

struct DynamicsOptions {
  Eigen::Vector3d gravity = standard_gravity();
  Eigen::VectorXd gear_ratios;  ///< z = diag(ratios); default all 1 (direct drives)
  int peak_samples = 50;        ///< samples per interval for the peak torque
};

/// OMPL's proposal of support curves around obstacles (pick-and-place tasks).
struct ProposalOptions {
  std::string planner = "RRTConnect";  ///< RRTConnect | BITstar | RRTstar | PRMstar
  double time_limit = 5.0;             ///< s, per stretch
  int max_iterations = 20000;          ///< planner iterations: the deterministic bound
  double support_spacing = 0.05;       ///< m along the guided point's trace
};

struct PlannerOptions {
  Metric metric = Metric::kTime;
  Selection selection = Selection::kTimed;
  int candidates = 16;  ///< k of the k-best sequences ranked by SOTOS duration
  Eigen::VectorXd velocity_limits;      ///< v^a_max per group joint
  Eigen::VectorXd energy_coefficients;  ///< d^a per group joint
  std::uint64_t seed = 1;
  bool continuation = true;  ///< seed ELMO at λ_{k+1} with the solutions at λ_k
  IkOptions ik;
  TimingOptions timing;       ///< SOTOS; acceleration limits live here
  DynamicsOptions dynamics;
  // Collision-aware planning (used when a FeasibilityChecker is given).
  bool collision_checking = true;  ///< check robot and objects when there is geometry
  double clearance = 0.0;     ///< m: closer than this counts as a collision
  bool self_collision = true;
  bool skip_never_touching = false;  ///< skip self pairs never in contact when sampled
  std::vector<std::pair<std::string, std::string>> allowed_collisions;  ///< pairs never checked
  bool lazy_edges = true;     ///< check only the edges of candidate paths (same optimum)
  /// Support-point insertion: the guided point's largest distance from C (m) and
  /// the hand's largest orientation error (rad) along an elementary motion.
  double max_deviation = std::numeric_limits<double>::infinity();
  double max_orientation_deviation = std::numeric_limits<double>::infinity();
  int max_insertions = 32;    ///< inserted points at most, then the plan fails
  ProposalOptions proposal;
};

/// Everything a plan needs, loaded and validated (see cell_loader.h).
struct Cell {
  std::string name;
  std::string file;  ///< the cell file, for messages
  RobotModel robot;
  PlanningGroup group;
  std::string urdf_path;
  std::vector<WorldObject> objects;
  TaskCoordinates coordinates = TaskCoordinates::kCylindrical;
  TaskOrientation orientation = TaskOrientation::kHandAngle;
  std::vector<SupportPoint> support_points;
  /// The task gave pick and place poses (with approach/retreat/via), not a point
  /// list: where the curve between given poses is infeasible, OMPL proposes one.
  bool pick_and_place = false;
  /// Tool-axis freedom (the paper's dim L_λ > 0): the rotation about the tool's z axis
  /// is sampled at these angles (rad) and MINPATH chooses it with the configuration.
  std::vector<double> free_axis_angles;
  std::optional<Eigen::VectorXd> start;  ///< the robot's current joint vector
  PlannerOptions planner;
};

enum class PlanStatus { kSuccess, kUnreachable, kNoSequence };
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

struct CollisionSummary {
  bool checked = false;
  double clearance = 0.0;
  long long node_checks = 0;
  long long edge_checks = 0;       ///< elementary motions checked
  long long edges_in_graph = 0;    ///< what eager checking of the last graph would check
  long long path_checks = 0;       ///< spline pieces of the timed trajectory checked
  long long distance_queries = 0;
  int infeasible_nodes = 0;
  std::vector<BlockedEdge> blocked_edges;  ///< of the last graph
  ContactReport min_clearance;     ///< closest approach along the planned trajectory
  double min_clearance_time = 0.0;
};

/// A sequence evaluated by SOTOS (the chosen one and its alternatives).
struct CandidateTiming {
  std::vector<int> sequence;
  std::string kind;         ///< "k-best #i" or "pure configuration j"
  double path_cost = 0.0;   ///< Σ τ or Σ ρ
  double time_scale_duration = 0.0;  ///< T of (3.1)
  double duration = 0.0;    ///< after SOTOS
  int stretch_iterations = 0;
  bool respects_start = true;  ///< false: violates task.start (reported, never chosen)
  double gain = 0.0;        ///< (T_this − T_chosen) / T_chosen
};

/// A drive torque above its effort limit.
struct TorqueExceedance {
  int joint = 0;
  double time = 0.0;      ///< of the largest exceedance
  double torque = 0.0;
  double limit = 0.0;
};

/// The timed trajectory with its dynamics, at the output samples.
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
};

struct StageTiming {
  std::string stage;
  double ms = 0.0;
};

struct Plan {
  PlanStatus status = PlanStatus::kSuccess;
  std::vector<SupportPointResult> points;
  ConfigurationGraph graph;
  std::optional<int> start_index;   ///< fixed start configuration in layer 0
  MinPathResult minpath;             ///< MINPATH's τ/ρ optimum (the paper's result)
  MinPathResult path;                ///< the planned sequence (timed selection or minpath)
  std::vector<CandidateTiming> candidates;  ///< sequences evaluated by SOTOS
  int chosen_candidate = -1;
  int candidates_pruned = 0;  ///< k-best sequences whose (3.1) time ≥ the best duration
  std::optional<TimeScalingResult> timing;  ///< SOTOS of the planned sequence
  TrajectorySamples samples;
  DynamicsSummary dynamics;
  CollisionSummary collision;
  std::vector<std::uint8_t> edge_state;    ///< per edge of the last graph: 0 unchecked, 1 free, 2 blocked
  std::vector<DeviationReport> deviation;  ///< per planned elementary motion (k → k+1)
  DeviationReport trajectory_deviation;    ///< of the timed spline motion
  int insertions = 0;
  std::vector<StretchReport> stretches;  ///< pick-and-place tasks: per stretch
  std::vector<std::string> warnings;   ///< torque exceedances, merged knots, ...
  std::vector<std::string> diagnosis;  ///< readable reasons when status != kSuccess
  std::vector<StageTiming> timings;    ///< per stage, then "total"
};

/// Runs the pipeline: ELMO on every support point, node feasibility, MINPATH over
/// the feasible Γ_L (lazy edge checks), support-point insertion where the motion
/// deviates from C or every motion of a stretch collides, SOTOS on the fastest
/// candidate, a continuous check of the timed motion, and the drive torques.
/// Without a checker nothing is collision-checked. Unreachable points and missing
/// sequences are ordinary outcomes (status and diagnosis).
Plan plan_cell(const Cell& cell, FeasibilityChecker* checker = nullptr);

/// The point of C at s ∈ [0, 1] between support points a and b: the interpolation of
/// their task coordinates, or, on a proposed stretch, the straight line between their
/// poses with the orientation slerped.
PoseTarget curve_target(const Cell& cell, const SupportPoint& a, const SupportPoint& b, double s);

/// The guided point's deviation from C along q(s), s ∈ [0, 1], between support
/// points a and b (C is the straight interpolation of their task coordinates).
DeviationReport deviation_from_curve(const Cell& cell, const SupportPoint& a, const SupportPoint& b,
                                     const std::function<Eigen::VectorXd(double)>& q_of_s, int samples);

/// The MINPATH search over the feasible subgraph: lazy (check the edges of the
/// current shortest path, mark failures, re-solve) or eager (check every edge
/// first). Both return the same optimum. Edge results are cached in `mask`
/// (edge_state: 0 unknown, 1 free, 2 blocked).
struct FeasiblePathResult {
  MinPathResult path;
  long long edge_checks = 0;
  std::vector<BlockedEdge> blocked;
};
FeasiblePathResult feasible_min_path(const ConfigurationGraph& graph, const EdgeMetric& metric,
                                     std::optional<int> fixed_start, GraphMask& mask,
                                     std::vector<std::uint8_t>& edge_state, FeasibilityChecker& checker, bool lazy);

/// SOTOS of one configuration sequence of the plan's graph.
TimeScalingResult time_scale_sequence(const Cell& cell, const ConfigurationGraph& graph,
                                      const std::vector<int>& sequence);

/// Drive torques and power along a timed trajectory (RNEA, equal to the Lagrange
/// form (4.1)-(4.3)), at the output samples; peaks on a denser grid.
void trajectory_dynamics(const Cell& cell, const TimeScalingResult& timing, TrajectorySamples& samples,
                         DynamicsSummary& summary);

/// ELMO at one target, over the free tool-axis rotations when the cell has them.
IkResult free_axis_ik(const Cell& cell, const PoseTarget& target, const std::vector<Eigen::VectorXd>& seeds, Rng& rng);

/// All configurations of every support point (ELMO over the whole curve), with
/// continuation when enabled. Exposed for benchmarks and tests.
std::vector<SupportPointResult> elmo(const Cell& cell);

}  // namespace cellplan
