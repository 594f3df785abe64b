#include "cellplan/holding.h"

#include <algorithm>

namespace cellplan {

Holding node_holding(const SupportPoint& p) {
  Holding h;
  h.part = p.carrying && p.action != GripperAction::kGrasp;
  return h;
}

void allow_support(FeasibilityChecker& checker, const Eigen::VectorXd& q, Holding& holding) {
  for (std::string& o : checker.part_contacts(q)) {
    if (std::find(holding.may_touch.begin(), holding.may_touch.end(), o) == holding.may_touch.end()) holding.may_touch.push_back(std::move(o));
  }
}

Holding motion_holding(FeasibilityChecker& checker, const SupportPoint& a, const Eigen::VectorXd& qa,
                       const SupportPoint& b, const Eigen::VectorXd& qb) {
  Holding h;
  h.part = a.carrying;
  if (!h.part) return h;
  if (a.action == GripperAction::kGrasp) allow_support(checker, qa, h);
  if (b.action == GripperAction::kRelease) allow_support(checker, qb, h);
  return h;
}

}  // namespace cellplan
