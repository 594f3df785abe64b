// The gripper curve C and its support points λ_k (the paper's section 1).
//
// A task gives the support points in cylindrical (r, ζ, ϑ) or Cartesian (x, y, z)
// coordinates with an optional hand orientation. Each becomes a PoseTarget for the
// guided frame T. C between support points is the straight interpolation of the
// task coordinates in λ (the paper's remark on straight pieces), so points can be
// inserted at any λ.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cellplan/frames.h"

namespace cellplan {

enum class TaskCoordinates { kCylindrical, kCartesian };
enum class TaskOrientation { kHandAngle, kRpy, kNone };

/// What the guided frame T must reach at one support point.
struct PoseTarget {
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();
  std::optional<Eigen::Matrix3d> R_WT;  ///< none: position only
};

/// One support point as written in the task: coordinates in the task's system.
/// cylindrical: c = (r, ζ, ϑ); cartesian: c = (x, y, z).
/// hand_angle: o = (χ); rpy: o = (roll, pitch, yaw); none: o empty.
struct TaskPoint {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::VectorXd o;
  int source_line = 0;  ///< line in the cell file, for messages (0 if inserted)
  std::string label;    ///< optional name from the cell file (default P1, P2, ...)
};

/// What the gripper does at a support point: the robot stops there for it.
enum class GripperAction { kNone, kGrasp, kRelease };
const char* to_string(GripperAction action);  ///< "close", "open", "none"

/// What C is between two support points: the task's curve, interpolated in task
/// coordinates between the given points, or the trace of a joint path — the guided
/// frame's pose along a path in joint space (a detour proposed around an obstacle).
enum class CurveKind { kGiven, kTraced };

struct SupportPoint {
  double lambda = 0.0;  ///< curve parameter in [0, 1]; given points at k/M
  TaskPoint point;
  PoseTarget target;
  bool inserted = false;  ///< inserted by the planner where the motion left C or collided
  /// kTraced: inside a traced stretch of C (a proposed detour's points, and the points
  /// inserted between them); plan.json calls such points "proposed".
  CurveKind curve = CurveKind::kGiven;
  /// Inside a traced stretch and at its ends: the joint path's configuration here.
  std::optional<Eigen::VectorXd> trace_q;
  std::string label;      ///< "P1", "P2", ... or the cell's label; "I1", ... inserted; "C1.1", ... proposed
  /// A pick (grasp) or place (release) with a gripper or a part: the motion comes to
  /// rest here for `dwell` seconds.
  GripperAction action = GripperAction::kNone;
  double dwell = 0.0;
  /// The carried part (task.part) is in the hand on the motion leaving this point: set
  /// from the pick up to the point before the place, and inherited by the points
  /// inserted or proposed in between.
  bool carrying = false;
  /// The one configuration allowed here (the ends of a loop from task.home): ELMO returns
  /// it instead of every solution of the pose, so the loop closes in joint space.
  std::optional<Eigen::VectorXd> pinned_q;
};

/// Whether C between consecutive points a and b is the trace of a joint path: one of them
/// lies inside a traced stretch and both carry the path's configuration.
bool traced_between(const SupportPoint& a, const SupportPoint& b);

/// The point d metres behind p along the hand's approach axis z_T (the pose from
/// which the hand moves d along its axis into p), in the task's coordinates.
/// Requires an orientation (hand_angle or rpy).
TaskPoint back_off(TaskCoordinates coords, TaskOrientation orient, const TaskPoint& p, double d);

/// Task coordinates of a pose of the guided frame (the inverse of make_target where
/// the pose has the task's form: for hand_angle, a tool y axis along e_ϑ).
TaskPoint task_point_of(TaskCoordinates coords, TaskOrientation orient, const Pose& X_WT);

/// Hand orientation of the paper's example: R_WT = Rz(ϑ)·Ry(π − χ). The tool's
/// z axis is sin χ·e_r(ϑ) − cos χ·e_3, its y axis e_ϑ; χ = 0 points the hand
/// straight down, χ = π/2 horizontally outward.
Eigen::Matrix3d hand_angle_rotation(double theta, double chi);

/// Position in W of task coordinates.
Eigen::Vector3d task_position(TaskCoordinates coords, const Eigen::Vector3d& c);

/// The target of the guided frame for one task point.
PoseTarget make_target(TaskCoordinates coords, TaskOrientation orient, const TaskPoint& p);

/// Support points λ_k = k/M, k = 0..M, labelled P1..P(M+1) as in the paper.
std::vector<SupportPoint> make_support_points(TaskCoordinates coords, TaskOrientation orient,
                                              const std::vector<TaskPoint>& points);

/// The point of C at λ between two support points a and b (linear in the task
/// coordinates, the hand angle or rpy angles included).
TaskPoint interpolate(const TaskPoint& a, const TaskPoint& b, double s);

}  // namespace cellplan
