// Joint position, velocity and effort limits, validated once (Drake's JointLimits).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace cellplan {

/// Limits of n joints. Invariants, checked in the constructor (throws InputError
/// naming the joint): all vectors of size n, no NaN, lower <= upper, velocity > 0,
/// effort > 0. Position bounds may be infinite (continuous joints).
class JointLimits {
 public:
  JointLimits() = default;
  JointLimits(std::vector<std::string> names, Eigen::VectorXd lower, Eigen::VectorXd upper,
              Eigen::VectorXd velocity, Eigen::VectorXd effort);

  int size() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  const Eigen::VectorXd& velocity() const { return velocity_; }
  const Eigen::VectorXd& effort() const { return effort_; }

  /// True if lower - tol <= q <= upper + tol componentwise.
  bool contains(const Eigen::VectorXd& q, double tol = 0.0) const;

 private:
  std::vector<std::string> names_;
  Eigen::VectorXd lower_, upper_, velocity_, effort_;
};

}  // namespace cellplan
