// The seam between the planner (core) and collision checking (FCL, in the
// collision component): the planner asks whether a configuration or a motion is
// feasible through this interface, as OMPL asks its StateValidityChecker and
// MotionValidator.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cellplan {

/// What the hand holds during a check. With `part`, the cell's carried part (task.part
/// with geometry) is attached to the guided frame and checked against the objects and
/// the arm's links (not the links rigidly fixed to the hand: the gripper holds it).
/// `may_touch` names the objects it is allowed to touch on this check: its support at
/// the pick or the place (the tray it lies in), found where the motion leaves or reaches
/// that support.
struct Holding {
  bool part = false;
  std::vector<std::string> may_touch;
};

/// Closest approach (or contact) between two bodies.
struct ContactReport {
  bool collision = false;  ///< closer than the clearance margin (or touching)
  double distance = std::numeric_limits<double>::infinity();  ///< m; 0 when touching
  std::string body_a, body_b;  ///< the pair: link or object names
  /// m the pair must keep: planner.clearance for a pair with an object or the carried
  /// part, planner.collision.self_clearance for two links.
  double clearance = 0.0;
};

/// A pair's closest approach measured along a motion, at path parameter s.
struct Approach {
  ContactReport contact;
  double s = 0.0;
};

/// Result of checking a continuous motion.
struct MotionReport {
  bool feasible = true;
  double s_blocked = 1.0;   ///< path parameter of the first blocked point (s ∈ [0, 1])
  ContactReport contact;    ///< at the blocked point, or the closest approach measured
  double s_closest = 0.0;   ///< where the closest approach was measured
  int queries = 0;          ///< distance queries made
  /// Per pair measured exactly, its closest approach measured; with an approach
  /// resolution, within that of the true one for the pairs inside their near-miss band.
  std::vector<Approach> approaches;
  /// The check gave up (its iteration cap) before proving the motion free: reported as
  /// not feasible, never as free.
  bool undecided = false;
};

class FeasibilityChecker {
 public:
  virtual ~FeasibilityChecker() = default;
  /// Is the configuration (group coordinates) free, with the clearance margin?
  virtual ContactReport check_configuration(const Eigen::VectorXd& q, const Holding& holding) = 0;
  ContactReport check_configuration(const Eigen::VectorXd& q) { return check_configuration(q, Holding{}); }
  /// Is the path q(s), s ∈ [0, 1], free? speed_bound[a] bounds |dq_a/ds| on it; the
  /// check is continuous (no tunnelling) under that bound.
  /// With approach_resolution > 0 (m) it also records each pair's closest approach
  /// (MotionReport::approaches) to within that distance wherever the pair is inside its
  /// near-miss band: the check of the delivered motion, whose approaches check reports.
  virtual MotionReport check_path(const std::function<Eigen::VectorXd(double)>& q_of_s,
                                  const Eigen::VectorXd& speed_bound, const Holding& holding,
                                  double approach_resolution) = 0;
  MotionReport check_path(const std::function<Eigen::VectorXd(double)>& q_of_s, const Eigen::VectorXd& speed_bound,
                          const Holding& holding) {
    return check_path(q_of_s, speed_bound, holding, 0.0);
  }
  MotionReport check_path(const std::function<Eigen::VectorXd(double)>& q_of_s, const Eigen::VectorXd& speed_bound) {
    return check_path(q_of_s, speed_bound, Holding{});
  }
  /// The elementary motion: the straight line in joint space from qa to qb.
  MotionReport check_motion(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, const Holding& holding = {}) {
    const Eigen::VectorXd dq = qb - qa;
    return check_path([&](double s) -> Eigen::VectorXd { return qa + s * dq; }, dq.cwiseAbs(), holding);
  }
  /// The smallest distance between any checked pair at q (for reports).
  virtual ContactReport proximity(const Eigen::VectorXd& q, const Holding& holding) = 0;
  ContactReport proximity(const Eigen::VectorXd& q) { return proximity(q, Holding{}); }
  /// Every checked pair closer than its clearance at q (check_configuration stops at the
  /// first): for diagnoses that name all of them.
  virtual std::vector<ContactReport> colliding_pairs(const Eigen::VectorXd& q, const Holding& holding) {
    const ContactReport c = check_configuration(q, holding);
    if (c.collision) return {c};
    return {};
  }
  /// The objects the carried part touches (closer than the clearance) at q: its support.
  virtual std::vector<std::string> part_contacts(const Eigen::VectorXd& q) {
    (void)q;
    return {};
  }
  /// A checker of the same scene with its own scratch, for another thread; null when
  /// this one cannot be shared out (its answers are then asked for on one thread).
  virtual std::unique_ptr<FeasibilityChecker> fork() const { return nullptr; }
  /// Adds the counters of a fork to this checker's.
  virtual void absorb(const FeasibilityChecker& fork) { (void)fork; }
  /// The checker for the verdict on a delivered motion: where the search measures on
  /// geometry that contains the exact one (convex covers of meshes), one that measures
  /// the exact geometry; else this one.
  virtual FeasibilityChecker& verifier() { return *this; }
};

}  // namespace cellplan
