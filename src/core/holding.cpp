#include "cellplan/holding.h"

#include <algorithm>

namespace cellplan {

Holding node_holding(const SupportPoint& p) {
  Holding h;
  h.part = p.carrying && p.action != GripperAction::kGrasp;
  return h;
}

Holding motion_holding(FeasibilityChecker& checker, const SupportPoint& a, const Eigen::VectorXd& qa,
                       const SupportPoint& b, const Eigen::VectorXd& qb) {
  Holding h;
  h.part = a.carrying;
  if (!h.part) return h;
  if (a.action == GripperAction::kGrasp) h.may_touch = checker.part_contacts(qa);
  if (b.action == GripperAction::kRelease) {
    for (std::string& o : checker.part_contacts(qb)) {
      if (std::find(h.may_touch.begin(), h.may_touch.end(), o) == h.may_touch.end()) h.may_touch.push_back(std::move(o));
    }
  }
  return h;
}

}  // namespace cellplan
