#include "cellplan/support_points.h"

#include <algorithm>
#include <cmath>

#include "cellplan/frames.h"

namespace cellplan {

const char* to_string(GripperAction action) {
  return action == GripperAction::kGrasp ? "close" : action == GripperAction::kRelease ? "open" : "none";
}

Eigen::Matrix3d hand_angle_rotation(double theta, double chi) {
  return (Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(M_PI - chi, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

Eigen::Vector3d task_position(TaskCoordinates coords, const Eigen::Vector3d& c) {
  if (coords == TaskCoordinates::kCartesian) return c;
  // r(x) = r·e_r(ϑ) + ζ·e_3 with e_r = cos ϑ e_1 + sin ϑ e_2.
  const double r = c[0], zeta = c[1], theta = c[2];
  return {r * std::cos(theta), r * std::sin(theta), zeta};
}

PoseTarget make_target(TaskCoordinates coords, TaskOrientation orient, const TaskPoint& p) {
  PoseTarget target;
  target.p_WT = task_position(coords, p.c);
  switch (orient) {
    case TaskOrientation::kHandAngle: {
      const double theta =
          coords == TaskCoordinates::kCylindrical ? p.c[2] : std::atan2(p.c[1], p.c[0]);
      target.R_WT = hand_angle_rotation(theta, p.o[0]);
      break;
    }
    case TaskOrientation::kRpy:
      target.R_WT = rotation_from_rpy(p.o[0], p.o[1], p.o[2]);
      break;
    case TaskOrientation::kNone:
      break;
  }
  return target;
}

std::vector<SupportPoint> make_support_points(TaskCoordinates coords, TaskOrientation orient,
                                              const std::vector<TaskPoint>& points) {
  std::vector<SupportPoint> out;
  const int M = static_cast<int>(points.size()) - 1;
  for (int k = 0; k <= M; ++k) {
    SupportPoint sp;
    sp.lambda = M > 0 ? static_cast<double>(k) / M : 0.0;
    sp.point = points[k];
    sp.target = make_target(coords, orient, points[k]);
    sp.label = points[k].label.empty() ? "P" + std::to_string(k + 1) : points[k].label;
    out.push_back(std::move(sp));
  }
  return out;
}

TaskPoint task_point_of(TaskCoordinates coords, TaskOrientation orient, const Pose& X_WT) {
  TaskPoint p;
  const Eigen::Vector3d x = X_WT.translation();
  const double theta = std::atan2(x.y(), x.x());
  p.c = coords == TaskCoordinates::kCartesian ? x : Eigen::Vector3d(std::hypot(x.x(), x.y()), x.z(), theta);
  const Eigen::Matrix3d R = X_WT.linear();
  switch (orient) {
    case TaskOrientation::kHandAngle: {
      // z_T = sin χ e_r − cos χ e_3.
      const Eigen::Vector3d e_r(std::cos(theta), std::sin(theta), 0);
      p.o = Eigen::VectorXd::Constant(1, std::atan2(R.col(2).dot(e_r), -R.col(2).z()));
      break;
    }
    case TaskOrientation::kRpy: {
      const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
      p.o = Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
      break;
    }
    case TaskOrientation::kNone:
      p.o = Eigen::VectorXd(0);
      break;
  }
  return p;
}

TaskPoint back_off(TaskCoordinates coords, TaskOrientation orient, const TaskPoint& p, double d) {
  const PoseTarget t = make_target(coords, orient, p);
  Pose X = Pose::Identity();
  X.linear() = *t.R_WT;
  X.translation() = t.p_WT - d * t.R_WT->col(2);
  TaskPoint out = task_point_of(coords, orient, X);
  out.label = p.label;
  if (orient == TaskOrientation::kHandAngle && coords == TaskCoordinates::kCylindrical) {
    out.o = p.o;  // the hand angle is unchanged by a move along the hand axis
    out.c[2] = p.c[2];
  }
  return out;
}

TaskPoint interpolate(const TaskPoint& a, const TaskPoint& b, double s) {
  TaskPoint p;
  p.c = (1 - s) * a.c + s * b.c;
  p.o = (1 - s) * a.o + s * b.o;
  return p;
}

bool traced_between(const SupportPoint& a, const SupportPoint& b) {
  return (a.curve == CurveKind::kTraced || b.curve == CurveKind::kTraced) && a.trace_q && b.trace_q;
}

}  // namespace cellplan
