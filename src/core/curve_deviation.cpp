#include "cellplan/curve_deviation.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "cellplan/forward_kinematics.h"

namespace cellplan {
namespace {

double rotation_angle(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}

}  // namespace

PoseTarget curve_target(const Cell& cell, const SupportPoint& a, const SupportPoint& b, double s) {
  if (traced_between(a, b)) {  // the guided frame's pose along the joint path
    const Pose X = tool_pose(cell.robot, cell.group, (1 - s) * *a.trace_q + s * *b.trace_q);
    PoseTarget t;
    t.p_WT = X.translation();
    if (cell.orientation != TaskOrientation::kNone) t.R_WT = X.linear();
    return t;
  }
  return make_target(cell.coordinates, cell.orientation, interpolate(a.point, b.point, s));
}

DeviationReport deviation_from_curve(const Cell& cell, const SupportPoint& a, const SupportPoint& b,
                                     const std::function<Eigen::VectorXd(double)>& q_of_s, int samples) {
  // C between a and b as a polyline of 32 pieces, with its orientations.
  constexpr int kCurve = 32;
  std::vector<PoseTarget> c;
  for (int i = 0; i <= kCurve; ++i) c.push_back(curve_target(cell, a, b, static_cast<double>(i) / kCurve));
  DeviationReport dev;
  for (int i = 0; i <= samples; ++i) {
    const Pose X = tool_pose(cell.robot, cell.group, q_of_s(static_cast<double>(i) / samples));
    const Eigen::Vector3d p = X.translation();
    double best = HUGE_VAL;
    int nearest_piece = 0;
    double nearest_u = 0;
    for (int k = 0; k < kCurve; ++k) {
      const Eigen::Vector3d& p0 = c[static_cast<std::size_t>(k)].p_WT;
      const Eigen::Vector3d d = c[static_cast<std::size_t>(k + 1)].p_WT - p0;
      const double u = d.squaredNorm() > 0 ? std::clamp((p - p0).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
      const double dist = (p0 + u * d - p).norm();
      if (dist < best) {
        best = dist;
        nearest_piece = k;
        nearest_u = u;
      }
    }
    dev.position = std::max(dev.position, best);
    const auto& ta = c[static_cast<std::size_t>(nearest_piece)];
    if (ta.R_WT) {
      const auto& tb = c[static_cast<std::size_t>(nearest_piece + 1)];
      const Eigen::Quaterniond qa(*ta.R_WT), qb(*tb.R_WT);
      const Eigen::Matrix3d R_C = qa.slerp(nearest_u, qb).toRotationMatrix();
      dev.orientation = std::max(dev.orientation, rotation_angle(R_C.transpose() * X.linear()));
    }
  }
  return dev;
}

std::vector<DeviationReport> elementary_motion_deviations(const Cell& cell, const std::vector<SupportPointResult>& points,
                                                          const ConfigurationGraph& graph, const std::vector<int>& seq) {
  std::vector<DeviationReport> out;
  for (int k = 0; k + 1 < graph.num_layers(); ++k) {
    const Eigen::VectorXd qa = Eigen::Map<const Eigen::VectorXd>(graph.config(k, seq[static_cast<std::size_t>(k)]), graph.dof);
    const Eigen::VectorXd qb = Eigen::Map<const Eigen::VectorXd>(graph.config(k + 1, seq[static_cast<std::size_t>(k + 1)]), graph.dof);
    out.push_back(deviation_from_curve(cell, points[static_cast<std::size_t>(k)].point, points[static_cast<std::size_t>(k + 1)].point,
                                       [&](double s) -> Eigen::VectorXd { return qa + s * (qb - qa); }, 16));
  }
  return out;
}

std::vector<int> deviating_stretches(const PlannerOptions& options, const std::vector<DeviationReport>& deviations) {
  std::vector<int> out;
  for (std::size_t k = 0; k < deviations.size(); ++k) {
    if (deviations[k].position > options.max_deviation || deviations[k].orientation > options.max_orientation_deviation) {
      out.push_back(static_cast<int>(k));
    }
  }
  return out;
}

}  // namespace cellplan
