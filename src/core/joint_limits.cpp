#include "cellplan/joint_limits.h"

#include <cmath>
#include <sstream>

#include "cellplan/error.h"

namespace cellplan {

JointLimits::JointLimits(std::vector<std::string> names, Eigen::VectorXd lower,
                         Eigen::VectorXd upper, Eigen::VectorXd velocity, Eigen::VectorXd effort)
    : names_(std::move(names)),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      velocity_(std::move(velocity)),
      effort_(std::move(effort)) {
  const auto n = static_cast<Eigen::Index>(names_.size());
  auto check_size = [&](const Eigen::VectorXd& v, const char* what) {
    if (v.size() != n) {
      std::ostringstream msg;
      msg << what << ": expected " << n << " values, got " << v.size();
      throw InputError(msg.str());
    }
  };
  check_size(lower_, "lower limits");
  check_size(upper_, "upper limits");
  check_size(velocity_, "velocity limits");
  check_size(effort_, "effort limits");
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::string& name = names_[i];
    std::ostringstream msg;
    if (std::isnan(lower_[i]) || std::isnan(upper_[i])) {
      msg << "joint '" << name << "': position limit is NaN";
    } else if (lower_[i] > upper_[i]) {
      msg << "joint '" << name << "': inverted position limits, lower " << lower_[i]
          << " > upper " << upper_[i];
    } else if (!(velocity_[i] > 0) || !std::isfinite(velocity_[i])) {
      msg << "joint '" << name << "': velocity limit must be positive and finite, got "
          << velocity_[i];
    } else if (!(effort_[i] > 0) || std::isnan(effort_[i])) {
      msg << "joint '" << name << "': effort limit must be positive, got " << effort_[i];
    } else {
      continue;
    }
    throw InputError(msg.str());
  }
}

bool JointLimits::contains(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != lower_.size()) return false;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!(q[i] >= lower_[i] - tol && q[i] <= upper_[i] + tol)) return false;
  }
  return true;
}

}  // namespace cellplan
