// The check of the delivered motion, stretch by stretch between support points: how far
// it departs from C, and (with a checker) a continuous collision check with a proven speed
// bound. With the time-optimal timing the geometry is the path q(s), fixed before timing,
// so the check runs on q(s) once; SOTOS's spline changes with its time scale, so its
// timed spline is checked.
#pragma once

#include <string>

#include "cellplan/cell.h"
#include "cellplan/feasibility.h"
#include "cellplan/plan.h"
#include "cellplan/timing.h"

namespace cellplan {

struct MotionCheckResult {
  int failed_stretch = -1;       ///< the first stretch (points k → k+1) that fails, or −1
  std::string why;               ///< "deviation" or "collision: bodies (distance)"
  DeviationReport deviation;     ///< largest over the stretches checked
  ContactReport closest;         ///< closest approach the collision check measured
  double closest_time = 0.0;
  std::vector<ClosestApproach> approaches;  ///< per pair measured, least margin first
  long long collision_checks = 0;
};

/// m: the closest approaches of the delivered motion are recorded to within this.
inline constexpr double kApproachResolution = 0.001;

/// approach_resolution > 0: also record each pair's closest approach to within it
/// (FeasibilityChecker::check_path), for the report of the final plan.
MotionCheckResult check_delivered_motion(const Cell& cell, const std::vector<SupportPointResult>& points,
                                         const TimingResult& timing, FeasibilityChecker* checker,
                                         double approach_resolution = 0.0);

/// "body / body (distance d m)".
std::string describe_contact(const ContactReport& contact);

}  // namespace cellplan
