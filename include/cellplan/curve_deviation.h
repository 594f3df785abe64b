// The gripper curve C between support points, and how far a motion departs from it.
#pragma once

#include <functional>

#include <Eigen/Core>

#include "cellplan/cell.h"
#include "cellplan/plan.h"

namespace cellplan {

/// The point of C at s ∈ [0, 1] between support points a and b: the interpolation of
/// their task coordinates, or, where C is traced (traced_between), the guided frame's pose along the
/// straight joint-space segment between their trace configurations.
PoseTarget curve_target(const Cell& cell, const SupportPoint& a, const SupportPoint& b, double s);

/// The guided point's deviation from C along q(s), s ∈ [0, 1], between support points a
/// and b, at samples + 1 evenly spaced s (C as a polyline of 32 pieces; the orientation
/// against C's slerp at the nearest point).
DeviationReport deviation_from_curve(const Cell& cell, const SupportPoint& a, const SupportPoint& b,
                                     const std::function<Eigen::VectorXd(double)>& q_of_s, int samples);

/// The deviation of each elementary motion of a sequence (straight joint-space line from
/// point k's configuration to point k+1's), 16 samples each.
std::vector<DeviationReport> elementary_motion_deviations(const Cell& cell, const std::vector<SupportPointResult>& points,
                                                          const ConfigurationGraph& graph, const std::vector<int>& sequence);

/// The stretches whose deviation exceeds the options' max_deviation or
/// max_orientation_deviation.
std::vector<int> deviating_stretches(const PlannerOptions& options, const std::vector<DeviationReport>& deviations);

}  // namespace cellplan
