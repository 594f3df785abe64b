// A workcell as the planner sees it: the robot model and its planning group, the
// objects of the environment, the task's support points and the planner's options.
// Loaded and validated by the cell loader (cell_loader.h); plain data, read-only to
// every stage.
#pragma once

#include <chrono>
#include <stdexcept>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cellplan/configuration_graph.h"
#include "cellplan/dynamics.h"
#include "cellplan/ik_all_solutions.h"
#include "cellplan/ik_solver.h"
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
/// after timing among the k best of Γ_L and the pure configuration sequences.
enum class Selection { kTimed, kProxy };

/// Where the drive-moment limits of the timing come from.
enum class TorqueLimitSource {
  kUrdf,  ///< the URDF's effort divided by the gear ratio (default)
  kNone,  ///< no torque limits: drive moments are only reported
  kCell,  ///< planner.torque_limits lists them, N·m per joint
};

struct DynamicsOptions {
  Eigen::Vector3d gravity = standard_gravity();
  Eigen::VectorXd gear_ratios;  ///< z = diag(ratios); default all 1 (direct drives)
  int peak_samples = 50;        ///< samples per interval for the peak torque
  TorqueLimitSource limit_source = TorqueLimitSource::kUrdf;
  /// M_max per group joint (drive side, N·m) that the time-optimal timing respects;
  /// none: drive moments are reported, not limited. Set by the cell loader.
  std::optional<Eigen::VectorXd> drive_moment_limits;
};

/// OMPL's proposal of support curves around obstacles (pick-and-place tasks).
struct ProposalOptions {
  std::string planner = "RRTConnect";  ///< RRTConnect | BITstar | RRTstar | PRMstar
  double time_limit = 5.0;             ///< s, per stretch
  int max_iterations = 20000;          ///< planner iterations: the deterministic bound
  double support_spacing = 0.05;       ///< m along the guided point's trace
  /// Proposals per blocked stretch, each from its own seed; the fastest timed one is kept.
  /// The defaults below were chosen by measurement: the figures are in docs/proposals.md.
  int count = 4;
  /// Shortcut attempts on each proposed joint path with its traversal time under the
  /// velocity limits (the paper's τ, max_a |Δq_a| / v_a per segment) as the cost, after
  /// OMPL's shortcutting for length; 0: OMPL's simplifier alone.
  int timed_shortcuts = 50;
  /// Passes pulling each proposed joint path taut for τ (relax_joint_path: every point
  /// towards its neighbours' middle, where the continuous check allows), after the
  /// shortcuts; 0: off.
  int relax_sweeps = 8;
  /// τ (s) of the pieces the relaxed path is cut into.
  double relax_piece = 0.1;
  /// Halton points of the deterministic joint-space roadmap (joint_roadmap.h) whose
  /// paths join the proposals when count > 1; 0: off.
  int roadmap_points = 300;
  /// Roadmap paths per goal configuration, each avoiding the points of those before.
  int roadmap_alternatives = 3;
};

/// A pair of bodies the collision checks leave out, and why: "declared" (the cell's
/// planner.collision.allowed) or "srdf: <its reason>" (robot.srdf's disable_collisions).
struct AllowedCollision {
  std::string a, b;
  std::string reason = "declared";
};

/// What the search measures large concave meshes on (CollisionOptions::geometry).
enum class CollisionGeometry { kHulls, kMesh };

/// What the collision checks count as a collision and which pairs of bodies they leave
/// out: the cell file's planner.clearance, self_collision, skip_never_touching and
/// allowed_collisions (collision_scene.h builds the scene from them).
struct CollisionOptions {
  /// m: an object or the carried part closer than this to the robot (or the part to
  /// an object) counts as a collision. 10 mm by default: a safety distance for the
  /// tolerances of a built cell; a cell that wants less says so (planner.clearance).
  double clearance = 0.01;
  /// m: the same between two links of the robot (planner.collision.self_clearance). 0 by
  /// default: the makers' collision meshes already enclose their links.
  double self_clearance = 0.0;
  /// check warns of a pair closer than this many times its clearance (a near miss).
  double near_miss_factor = 2.0;
  bool self_collision = true;
  /// Pairs never checked (link, object or part names), besides those the scene finds itself.
  std::vector<AllowedCollision> allowed;
  int sampling = 300;       ///< random configurations to find always- and never-touching pairs
  /// Also skip self pairs never in contact in the samples (MoveIt's setup assistant
  /// does this by default). Off by default: a rare contact the samples missed would
  /// then go unchecked.
  bool skip_never_touching = false;
  /// Conservative-advancement steps of one continuous check; a check that needs more
  /// answers "not proven free" (never "free").
  long long max_advancement_steps = 10000000;
  /// Distances between two convex shapes (a box, a cylinder, a convex mesh) by GJK with a
  /// certified lower bound (convex_distance.h) instead of FCL's triangle-pair BVH
  /// distance: the same answer within 1e-9 m, several times faster. Off: FCL everywhere.
  bool convex_distance = true;
  /// What the search measures meshes on (planner.collision.geometry): hulls — a concave
  /// mesh of over 512 triangles as convex hulls that contain it (convex_cover.h), the
  /// delivered motion verified on the meshes — or mesh.
  CollisionGeometry geometry = CollisionGeometry::kHulls;
  double hull_excess = 0.005;  ///< m: a cover's parts are cut until their hulls exceed them by less
  int max_hulls = 32;          ///< hulls per mesh at most
  /// Covers are kept in this folder by content hash; unset: default_cache_dir()
  /// ($CELLPLAN_CACHE_DIR, ...); "": none kept.
  std::optional<std::string> cache_dir;
};

struct PlannerOptions {
  Metric metric = Metric::kTime;
  Selection selection = Selection::kTimed;
  int candidates = 16;  ///< k of the k-best sequences ranked by their timed duration
  Eigen::VectorXd velocity_limits;      ///< v^a_max per group joint
  Eigen::VectorXd energy_coefficients;  ///< d^a per group joint
  std::uint64_t seed = 1;
  /// Threads for the stages that split their work (ELMO, node checks, candidate
  /// timing); 0: the machine's cores. The plan does not depend on it.
  int threads = 0;
  bool continuation = true;  ///< seed ELMO at λ_{k+1} with the solutions at λ_k
  IkOptions ik;
  TimingOptions timing;       ///< method (topp | sotos), acceleration and jerk limits, output
  DynamicsOptions dynamics;
  // Collision-aware planning (used when a FeasibilityChecker is given).
  bool collision_checking = true;  ///< check robot and objects when there is geometry
  CollisionOptions collision;      ///< clearance, self collision, pairs left out
  /// Record the final motion's closest approach per pair (check's list and near misses);
  /// off for the stretches planned on the way, whose motions are not delivered.
  bool report_approaches = true;
  bool lazy_edges = true;     ///< check only the edges of candidate paths (same optimum)
  /// Support-point insertion: the guided point's largest distance from C (m) and
  /// the hand's largest orientation error (rad) along an elementary motion.
  double max_deviation = std::numeric_limits<double>::infinity();
  double max_orientation_deviation = std::numeric_limits<double>::infinity();
  int max_insertions = 32;    ///< inserted points at most, then the plan fails
  double joint_margin = 5.0 * M_PI / 180.0;  ///< rad: `check` warns when a rotary joint comes closer to a limit
  ProposalOptions proposal;
  /// planner.time_budget (s): a plan not done by then stops as an ordinary outcome
  /// (status time_budget_exceeded, exit 1). plan_with_checks sets `deadline` from it;
  /// the stages ask check_time_budget between steps of their work.
  double time_budget = 300;
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

/// The plan ran out of planner.time_budget (thrown by check_time_budget between steps of
/// a stage, caught where the plan is assembled: an ordinary outcome, not bad input).
class TimeBudgetExceeded : public std::runtime_error {
 public:
  explicit TimeBudgetExceeded(const std::string& stage) : std::runtime_error(stage) {}
};

/// Throws TimeBudgetExceeded(stage) when `options` carry a deadline that has passed.
inline void check_time_budget(const PlannerOptions& options, const char* stage) {
  if (options.deadline && std::chrono::steady_clock::now() > *options.deadline) throw TimeBudgetExceeded(stage);
}

/// Everything a plan needs, loaded and validated (see cell_loader.h).
/// robot.controller: how the robot's own controller numbers and measures its axes, for
/// the controller programs and streams (controller_export.h). The controller's axis i is
/// sign_i · q_i + offset_i (rad) of the URDF's joint values, then, with j23_coupled (an
/// ABB arm with a parallel linkage whose URDF models it as a serial chain, as
/// ROS-Industrial's abb_driver does), axis 3 += axis 2; the controller shows degrees
/// (ABB, KUKA) or radians (UR).
struct ControllerConvention {
  std::string vendor;  ///< "ur", "abb" or "kuka"
  std::string model;   ///< ur: "e-series" (500 Hz) or "cb3" (125 Hz); abb: "irc5"; kuka: "krc4"
  Eigen::VectorXd signs, offsets;
  bool j23_coupled = false;
  /// The gripper's output: UR digital_out number, ABB signal name, KUKA $OUT index.
  std::string gripper_output;
};

struct Cell {
  std::string name;
  std::string file;  ///< the cell file, for messages
  RobotModel robot;
  PlanningGroup group;
  /// ELMO's solver for this robot (robot.ik): numeric, or a closed form whose parameters
  /// the loader verified against the URDF. Immutable; copies of the cell share it.
  std::shared_ptr<const IkSolver> ik_solver = numeric_ik_solver();
  std::string urdf_path;                      ///< robot.urdf: a URDF or a xacro file
  /// Where each moving link's mass and inertia and each group joint's effort came from:
  /// "urdf", "dynamics file" (robot.dynamics) or "none" (plan.json dynamics_sources).
  std::map<std::string, std::string> link_dynamics_source, joint_effort_source;
  std::vector<std::string> description_files;  ///< a xacro's files read: itself, its includes, YAML (empty for a URDF)
  Pose base_pose = Pose::Identity();   ///< robot.pose: the URDF root link in the world
  std::optional<ToolDescription> tool;  ///< the cell's tool (its TCP is the guided frame)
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
  /// task.part: the part carried from the pick to the place, its mass properties in the
  /// guided (TCP) frame; it weighs in the dynamics and the torque limits in between.
  std::optional<Inertial> part;
  /// task.part.geometry: the part's shapes in the guided (TCP) frame; while it is carried
  /// they are checked against the cell (holding.h). Empty: the part only weighs.
  std::vector<Geometry> part_geometry;
  std::string part_name = "part";  ///< task.part.name, for contacts and messages
  std::optional<ControllerConvention> controller;  ///< robot.controller
  /// robot.rated_payload: the data sheet's rated payload (kg); `check` refuses a tool and
  /// part heavier than it.
  std::optional<double> rated_payload;
  /// Where the position and velocity limits come from: "urdf", or "cell" when
  /// robot.joint_limits / planner.velocity_limits give them (plan.json limit_sources).
  std::string position_limits_source = "urdf", velocity_limits_source = "urdf";
  /// robot.limit_sources: what the numbers of a limit are, per kind (position, velocity,
  /// acceleration, jerk, torque): "data sheet" or "estimate". An estimated torque limit
  /// leaves the torques not verified; other estimates are warnings.
  std::map<std::string, std::string> limit_provenance;
  PlannerOptions planner;
};

}  // namespace cellplan
