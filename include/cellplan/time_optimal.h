// Time-optimal path parameterisation (TOPP) of a geometric path q(s): the fastest
// s(t), at rest at both ends, under per-joint limits on |q̇| (v_max), |q̈| (a_max), the
// drive moments |M^s| = |τ_a / r_a| (M_max) and, optionally, the jerk |q⃛| (j_max).
//
// Method (docs/timing.md gives the reasoning): reachability analysis in the phase plane
// x = ṡ², u = s̈ on a grid s_0 < … < s_N that contains the path knots (the TOPP-RA class:
// a backward pass computes the controllable sets K_i, a forward pass takes the largest
// u that stays controllable; each stage is a two-variable LP solved exactly by clipping
// its constraint polygon). s̈ is constant on every grid interval, so x(s) is linear there.
//
// Exact between grid points, not only at them:
// - velocity and acceleration are imposed at both ends of every interval (collocation)
//   and then certified on the whole interval in closed form (on an interval q̇² = q'²x
//   is a quintic whose interior extrema are the roots of the quadratic q̈(s); q̈ is a
//   quadratic); an interval that exceeds gets its own limits tightened by its exceedance
//   and the profile is solved again (local repair);
// - drive moments are imposed through rigorous enclosures of a(s), b(s), g(s)
//   (path_dynamics.h) over each interval, so they hold everywhere by construction.
// A uniform slow-down, exact for q̇ (1/c), q̈ (1/c²) and q⃛ (1/c³), ends a repair that
// has not converged. Jerk limits: the jerk-free optimum's s(t) is smoothed by a moving
// average of width w in time (an FIR filter: s̈ becomes continuous, s⃛ bounded), q(t) is
// composed exactly (degree 9 per piece), every limit is certified on every piece from its
// polynomial, and w and the local limits are repaired until all hold.
//
// The delivered Trajectory is that composition: q(t) piecewise polynomial, exact.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/joint_path.h"
#include "cellplan/path_dynamics.h"
#include "cellplan/robot_model.h"
#include "cellplan/trajectory.h"

namespace cellplan {

/// The limits a parameterisation respects (per joint of the path).
struct PathLimits {
  Eigen::VectorXd velocity;                     ///< v_max > 0
  std::optional<Eigen::VectorXd> acceleration;  ///< a_max > 0
  std::optional<Eigen::VectorXd> jerk;          ///< j_max > 0
  /// M_max per joint (drive side, N·m); +inf: no limit for that joint. Needs `model`.
  std::optional<Eigen::VectorXd> drive_moment;
  Eigen::VectorXd gear_ratios;  ///< r_a: M^s = τ_a / r_a; empty: all 1
  const RobotModel* model = nullptr;
  const PlanningGroup* group = nullptr;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.80665);
};

struct ToppOptions {
  int grid_intervals = 0;    ///< grid intervals along the whole path; 0: automatic
  int max_repairs = 40;      ///< local repairs, then a uniform slow-down
  double tolerance = 1e-9;   ///< relative: a limit holds when max / limit ≤ 1 + tolerance
  double period = 0.0;       ///< > 0: the duration is rounded up to a whole number of periods
  bool trajectory = true;    ///< false: only the duration and knot times (ranking candidates)
  bool phase_plane = true;   ///< the phase plane and active limits (plots, plan.json)
};

enum class LimitKind { kNone, kVelocity, kAcceleration, kDriveMoment, kJerk };
const char* to_string(LimitKind kind);

/// A stretch of the motion on which one limit is active.
struct ActiveLimit {
  double s0 = 0, s1 = 0;  ///< path parameter
  double t0 = 0, t1 = 0;  ///< time
  LimitKind kind = LimitKind::kNone;
  int joint = -1;
};

/// The phase plane (s, ṡ) of the solution, for plots: the profile at the grid points and
/// the maximum velocity curve (the largest ṡ any admissible s̈ allows there).
struct PhasePlane {
  std::vector<double> s, sd, sd_max;
  /// With jerk limits: the delivered (smoothed) profile, at the starts of its pieces.
  std::vector<double> smoothed_s, smoothed_sd;
};

/// Why a parameterisation failed (the message says where and which drive).
enum class ToppFailure {
  kNone,
  kHoldingTorque,       ///< a drive cannot hold the arm against gravity on the path
  kNoAdmissibleMotion,  ///< the limits leave no admissible motion somewhere
  kTorqueUncertified,   ///< the drive moments could not be certified, not even slowed down
  kJerkUncertified,     ///< the jerk-limited motion could not be certified
  kPeriodRounding,      ///< rounding up to whole output periods breaks a drive moment
};
const char* to_string(ToppFailure failure);
/// What the time-optimal parameterisation tells beside the motion: its profile, phase
/// plane, active limits and how it was reached. A timed motion of either method carries
/// it (TimingResult::topp).
struct ToppDetails {
  /// s(t) at the grid points (or, with jerk limits, the starts of the composed pieces):
  /// increasing pairs; between them s(t) is monotone.
  std::vector<double> profile_s, profile_t;
  PhasePlane phase;
  std::vector<ActiveLimit> active;  ///< merged stretches where a limit is active
  int grid_intervals = 0;
  int repairs = 0;            ///< re-solves after a certification found an exceedance
  int solves = 0;             ///< profiles solved (lazy torque constraints and refinements add some)
  double slowdown = 1.0;      ///< final uniform slow-down factor (1: none needed)
  double law_slowdown = 1.0;  ///< with jerk limits: the part of it applied to the smoothed time law
  bool rest_to_rest = true;   ///< false: velocity limits only, ṡ jumps at the ends
  double jerk_window = 0.0;   ///< s, the FIR window (0 without jerk limits)
  double jerk_free_duration = 0.0;  ///< with jerk limits: the jerk-free optimum's T
};
struct ToppResult {
  bool ok = false;
  ToppFailure failure = ToppFailure::kNone;
  std::string message;        ///< why not, when !ok (which limit, which joint, where)
  int failed_knot = -1;       ///< the path piece (between knots k and k+1) where it failed
  double duration = 0.0;      ///< T
  Trajectory trajectory;      ///< q(t): the path composed with s(t) (when requested)
  std::vector<double> knot_times;  ///< t at each path knot
  ToppDetails details;
  /// Certified maxima per joint over the delivered motion: exact for q̇, q̈, q⃛ (q⃛ inside
  /// pieces when q̈ jumps at grid points, i.e. without jerk limits); a proven upper bound
  /// for |M^s| (and the largest value at the grid points, a lower bound).
  Eigen::VectorXd max_velocity, max_acceleration, max_jerk, max_drive_moment;
  bool acceleration_continuous = false;
};
/// The time-optimal parameterisation of `path` under `limits`. A path of one knot
/// gives a zero-duration motion. Infeasible limits (a drive that cannot hold the arm
/// against gravity somewhere on the path) are an ordinary outcome: ok = false.
ToppResult time_optimal_parameterization(const JointPath& path, const PathLimits& limits,
                                         const ToppOptions& options = {});

/// A lower bound of the duration of any motion through the path's knots, in order, at
/// rest at both ends: Σ_k max_a |Δq^a|/v^a (the time scale (3.1)) and, with acceleration
/// limits, per joint the rest-to-rest time of its total travel Σ_k |Δq^a|.
double kinematic_lower_bound(const std::vector<Eigen::VectorXd>& configurations, const PathLimits& limits);

}  // namespace cellplan
