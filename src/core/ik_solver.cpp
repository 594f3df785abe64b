#include "cellplan/ik_solver.h"

namespace cellplan {

IkResult NumericIkSolver::solve(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                                const IkOptions& options, const std::vector<Eigen::VectorXd>& seeds, Rng& rng) const {
  return ik_all_solutions(model, group, target, options, seeds, rng);
}

IkResult ClosedFormIkSolver::solve(const RobotModel& model, const PlanningGroup& group, const PoseTarget& target,
                                   const IkOptions& options, const std::vector<Eigen::VectorXd>& seeds, Rng& rng) const {
  if (!closed_form_for(target, options)) return ik_all_solutions(model, group, target, options, seeds, rng);
  Pose X = Pose::Identity();
  X.linear() = *target.R_WT;
  X.translation() = target.p_WT;
  if (group.mounted) X = group.X_WB.inverse(Eigen::Isometry) * X * group.X_FT.inverse(Eigen::Isometry);  // the flange in the base
  if (!frames_.identity()) X = frames_.X_BS.inverse(Eigen::Isometry) * X * frames_.X_EF.inverse(Eigen::Isometry);
  return closed_form_solutions(model, group, target, options, branches(X));
}

std::array<OpwSolution, 8> OpwIkSolver::branches(const Pose& X_SE) const { return opw_inverse(parameters_, X_SE); }

std::array<OpwSolution, 8> UrIkSolver::branches(const Pose& X_SE) const {
  const std::array<UrSolution, 8> ur = ur_inverse(parameters_, X_SE);
  std::array<OpwSolution, 8> out{};
  for (std::size_t b = 0; b < 8; ++b) out[b] = OpwSolution{ur[b].q, ur[b].valid, ur[b].wrist_singular};
  return out;
}

std::shared_ptr<const IkSolver> numeric_ik_solver() {
  static const std::shared_ptr<const IkSolver> solver = std::make_shared<NumericIkSolver>();
  return solver;
}

}  // namespace cellplan
