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
#include "cellplan/planning_problem.h"
#include "cellplan/timing.h"

namespace cellplan {

/// Why a stretch of the delivered motion fails its check.
enum class MotionFailure {
  kNone,
  kDeviation,   ///< the guided point or the hand leaves C by more than planner.max_*deviation
  kCollision,   ///< a pair comes within its clearance (contact names it)
  kUndecided,   ///< the continuous check reached its iteration cap before proving it free
};

struct MotionCheckResult {
  int failed_stretch = -1;       ///< the first stretch (points k → k+1) that fails, or −1
  MotionFailure failure = MotionFailure::kNone;
  ContactReport contact;         ///< kCollision: the pair and its distance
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
MotionCheckResult check_delivered_motion(const PlanningProblem& problem, const std::vector<SupportPointResult>& points,
                                         const TimingResult& timing, FeasibilityChecker* checker,
                                         double approach_resolution = 0.0);

/// "body / body (distance d m)".
std::string describe_contact(const ContactReport& contact);

/// The failure in words: "deviation", "collision: body / body (distance d m)", ...
std::string describe_failure(const MotionCheckResult& result);

}  // namespace cellplan
