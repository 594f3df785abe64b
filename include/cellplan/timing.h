// The timing stage: a configuration sequence (one per support point) becomes a timed
// motion q(t), the cell's way — the time-optimal parameterisation of the geometric path
// through the configurations (default: time_optimal.h, joint_path.h), or the paper's
// SOTOS (time_scaling.h). Both deliver a piecewise-polynomial Trajectory and its exact
// maxima, so every later stage (checks, dynamics, outputs) reads one kind of result.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cellplan/cell.h"
#include "cellplan/joint_path.h"
#include "cellplan/planning_problem.h"
#include "cellplan/time_optimal.h"
#include "cellplan/time_scaling.h"
#include "cellplan/trajectory.h"

namespace cellplan {

using TimingMethod = TimingOptions::Method;
const char* to_string(TimingMethod method);

/// A gripper action in the timed motion: the robot rests at `label` from `time` for
/// `duration` seconds.
struct TimedEvent {
  double time = 0.0, duration = 0.0;
  GripperAction action = GripperAction::kNone;
  std::string label;
};

/// Where a timed motion comes to rest: the support points (indices into the sequence,
/// increasing) with a gripper action, each for its dwell. Between a grasp and the next
/// release the part is carried: those segments are timed, and their torques computed,
/// on `carrying` (the robot with the part on the TCP, robot_with_part; null: the part
/// weighs nothing).
struct MotionStops {
  std::vector<int> index;
  std::vector<double> dwell;
  std::vector<GripperAction> action;
  std::vector<std::string> label;
  const RobotModel* carrying = nullptr;
  bool empty() const { return index.empty(); }
};

/// A timed configuration sequence, the same record for both methods; what each method
/// tells beside the motion is in its details (`topp` or `sotos`, the other left empty).
struct TimingResult {
  TimingMethod method = TimingMethod::kTopp;
  bool ok = false;
  std::string message;                      ///< why not, when !ok
  double duration = 0.0;                    ///< T
  Trajectory trajectory;                    ///< q(t) (empty when only the duration was asked)
  std::vector<double> initial_time_scale;   ///< (3.1) of the sequence
  std::vector<double> knot_of_support_point;  ///< t of each support point
  /// Exact maxima per joint of |q̇|, |q̈|, |q⃛| (the jerk inside the pieces where q̈ jumps),
  /// and a certified bound of the drive moments |M^s| (topp with torque limits; else empty).
  Eigen::VectorXd max_velocity, max_acceleration, max_jerk, max_drive_moment;
  bool acceleration_continuous = false;
  std::vector<std::string> notes;           ///< merged repeated configurations, single point, ...
  SotosDetails sotos;  ///< method sotos: the stretching
  ToppDetails topp;    ///< method topp: the profile, phase plane and active limits
  std::optional<JointPath> path;            ///< topp: the geometric path q(s)
  std::vector<int> path_knot_of_support_point;  ///< topp: the path knot of each support point
  // Stops (gripper actions): the motion is timed in segments at rest at both ends.
  std::vector<TimedEvent> events;
  std::vector<std::pair<double, double>> carrying;  ///< time intervals with the part on the TCP
  int segments = 1;
};
enum class TimingDetail {
  /// The duration for ranking candidates: knot times and maxima, no trajectory. With jerk
  /// limits, the jerk-free optimum (the chosen sequence is then timed with them).
  kRanking,
  kFull,  ///< the trajectory, its maxima and (topp) the phase plane
};

/// The limits the run's options impose on the timing of the cell's planning group, torque
/// limits computed on `robot` (the cell's, or robot_with_part). `robot` outlives the limits.
PathLimits path_limits(const PlanningProblem& problem, const RobotModel& robot);

/// Times `configurations` (group coordinates, one per support point) as the run's options
/// say; with stops, segment by segment, each at rest at both ends, the dwells between.
TimingResult time_configurations(const PlanningProblem& problem, const std::vector<Eigen::VectorXd>& configurations,
                                 TimingDetail detail, const MotionStops* stops = nullptr);

/// The cell's robot with task.part on the guided frame (the TCP link carries its mass);
/// the robot itself without a part.
RobotModel robot_with_part(const Cell& cell);

/// The time at which a topp motion reaches path parameter s (linear between the
/// profile's samples; exact at them).
double time_at_path_parameter(const TimingResult& timing, double s);

/// The output sample times of a timed motion: output_samples per support interval, or
/// every output_period seconds (ending exactly at T).
std::vector<double> output_sample_times(const PlanningProblem& problem, const TimingResult& timing);

}  // namespace cellplan
